// Implicit transient integration with gap elements (transient_integrator.h, METHODS.md §6–7).
#include "flexrom/core/transient_integrator.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>

#include "flexrom/core/modal_solver.h"
#include "transient/effective_solver.h"

namespace flexrom::core {

using detail::EffectiveSolver;
using detail::StepMatrices;
using Clock = std::chrono::steady_clock;

std::string TransientOptions::validate() const {
  if (method == Method::HHT && !(alpha >= -1.0 / 3.0 && alpha <= 0))
    return fmt::format("HHT alpha must be in [-1/3, 0], got {}", alpha);
  if (segments.empty()) return "no time steps given";
  for (const auto& s : segments) {
    if (s.steps < 1) return "every time-step segment needs at least one step";
    if (!(s.dt > 0) || !std::isfinite(s.dt)) return fmt::format("time step must be > 0, got {}", s.dt);
    if (s.every < 1) return "output interval (NO) must be >= 1";
  }
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (max_cuts < 0) return "max_cuts must be >= 0";
  if (max_bisections < 0) return "max_bisections must be >= 0";
  if (!(event_tolerance > 0 && event_tolerance < 0.5)) return "event_tolerance must be in (0, 0.5)";
  return {};
}

std::string TransientSummary::report() const {
  std::string s = fmt::format(
      "{} steps ({} more cut at contact instants, {} halved), {} Newton iterations (at most {} in a step), {} gap "
      "events, {} factorizations, {}; worst relative residual {:.1e}",
      steps, cut_steps, bisections, newton_iterations, max_iterations_used, events, factorizations, solver,
      max_residual);
  for (const auto& w : warnings) s += "\nwarning: " + w;
  return s;
}

namespace {

double elapsed(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// y = A x for a matrix kept dense (modal and dense forms, after the basis change) or sparse.
struct Op {
  bool dense = false;
  Eigen::MatrixXd D;
  SparseMatrix S;
  long rows() const { return dense ? D.rows() : S.rows(); }
  void apply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
    if (dense)
      y.noalias() = D * x;
    else
      y = S * x;
  }
};

// The system in the integrator's coordinates (the modal form changes the basis: u = Φ q).
struct Internal {
  StepMatrices m;
  Eigen::MatrixXd B;  // n × gaps
  std::vector<GapLaw> laws;
  Op load, output, rK, rM;
  Eigen::MatrixXd rgap;
  SparseMatrix rload;
  Eigen::VectorXd u0, v0;
  std::string name;
};

bool is_diagonal(const SparseMatrix& A) {
  for (long k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it)
      if (it.row() != it.col() && it.value() != 0) return false;
  return true;
}

// The modes that carry modal damping, with their D = 2ζω (rigid-body modes, ω = 0, carry none).
void modal_damping_vectors(const Eigen::VectorXd& lambda, const Eigen::MatrixXd& phi, const TransientDamping& d,
                           StepMatrices& m) {
  long count = d.modal_modes > 0 ? std::min<long>(d.modal_modes, lambda.size()) : lambda.size();
  std::vector<long> keep;
  for (long j = 0; j < count; ++j)
    if (lambda[j] > 0) keep.push_back(j);
  m.Phi.resize(phi.rows(), long(keep.size()));
  m.D.resize(long(keep.size()));
  for (size_t k = 0; k < keep.size(); ++k) {
    m.Phi.col(long(k)) = phi.col(keep[k]);
    m.D[long(k)] = 2 * d.modal_ratio * std::sqrt(lambda[keep[k]]);
  }
}

Internal prepare(const TransientSystem& sys, const TransientOptions& o, TransientSummary& summary) {
  const long n = sys.size();
  const long ng = long(sys.gaps.size());
  const long nch = sys.load_map.cols();
  auto bad = [](const std::string& what) { throw InputError("transient system: " + what); };
  if (n == 0) bad("no degrees of freedom");
  if (sys.K.cols() != n || sys.M.rows() != n || sys.M.cols() != n) bad("K and M must be square and of one size");
  if (sys.load_map.rows() != n) bad("the load map must have one row per coordinate");
  if (nch > 0 && (!sys.loads || sys.loads->channels() != nch))
    bad(fmt::format("the load map has {} channels, the time functions {}", nch, sys.loads ? sys.loads->channels() : 0));
  if (sys.u0.size() && sys.u0.size() != n) bad("u0 has the wrong size");
  if (sys.v0.size() && sys.v0.size() != n) bad("v0 has the wrong size");
  if (sys.output.size() && sys.output.cols() != n) bad("output rows must act on the coordinates");
  const long nr = sys.reaction_K.rows();
  if (nr && (sys.reaction_K.cols() != n || sys.reaction_M.rows() != nr || sys.reaction_M.cols() != n))
    bad("reaction rows must act on the coordinates");
  if (nr && sys.reaction_gap.size() && (sys.reaction_gap.rows() != nr || sys.reaction_gap.cols() != ng))
    bad("reaction_gap must be reactions × gaps");
  if (nr && sys.reaction_load.size() && (sys.reaction_load.rows() != nr || sys.reaction_load.cols() != nch))
    bad("reaction_load must be reactions × channels");
  if (sys.damping.modal_ratio < 0 || sys.damping.mass < 0 || sys.damping.stiffness < 0)
    bad("damping coefficients must not be negative");

  Internal in;
  in.m.n = n;
  in.m.alpha_m = sys.damping.mass;
  in.m.beta_k = sys.damping.stiffness;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, ng);
  for (long i = 0; i < ng; ++i) {
    for (const auto& [k, v] : sys.gaps[size_t(i)].b) {
      if (k < 0 || k >= n) bad(fmt::format("gap {} acts on coordinate {} of {}", sys.gaps[size_t(i)].id, k, n));
      B(k, i) += v;
    }
    in.laws.push_back(sys.gaps[size_t(i)].law);
  }
  Eigen::VectorXd u0 = sys.u0.size() ? sys.u0 : Eigen::VectorXd::Zero(n);
  Eigen::VectorXd v0 = sys.v0.size() ? sys.v0 : Eigen::VectorXd::Zero(n);
  in.rgap = nr && sys.reaction_gap.size() ? sys.reaction_gap : Eigen::MatrixXd::Zero(nr, ng);
  in.rload = nr && sys.reaction_load.size() ? sys.reaction_load : SparseMatrix(nr, nch);

  using S = TransientOptions::Solver;
  S form = o.solver;
  if (form == S::Automatic) form = n <= o.modal_limit ? S::Modal : S::Sparse;
  if (form == S::Modal) {
    const Eigen::MatrixXd Md = Eigen::MatrixXd(sys.M);
    Eigen::LLT<Eigen::MatrixXd> llt(Md);
    if (llt.info() != Eigen::Success) {
      if (o.solver == S::Modal) bad("modal coordinates need a positive definite mass matrix");
      form = n <= o.modal_limit ? S::Dense : S::Sparse;
    }
  }
  Eigen::VectorXd lambda;
  Eigen::MatrixXd phi;
  const bool modal_damping = sys.damping.modal_ratio > 0;
  if (form == S::Modal || (form == S::Dense && modal_damping)) {
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(sys.K), Eigen::MatrixXd(sys.M));
    if (es.info() != Eigen::Success) bad("the eigenproblem of (K, M) failed (M not positive definite?)");
    lambda = es.eigenvalues();
    phi = es.eigenvectors();  // M-normalized
  }
  if (form == S::Modal) {
    // u = Φ q: K -> diag(λ), M -> I, Rayleigh and modal damping diagonal.
    in.m.form = StepMatrices::Form::Modal;
    in.m.lambda = lambda;
    in.m.w_diag = Eigen::VectorXd::Constant(n, sys.damping.mass);
    if (modal_damping) {
      long count = sys.damping.modal_modes > 0 ? std::min<long>(sys.damping.modal_modes, n) : n;
      for (long j = 0; j < count; ++j)
        if (lambda[j] > 0) in.m.w_diag[j] += 2 * sys.damping.modal_ratio * std::sqrt(lambda[j]);
    }
    in.B = phi.transpose() * B;
    in.load = {true, phi.transpose() * sys.load_map, {}};
    in.output = {true, sys.output.size() ? Eigen::MatrixXd(sys.output * phi) : Eigen::MatrixXd(0, n), {}};
    in.rK = {true, nr ? Eigen::MatrixXd(sys.reaction_K * phi) : Eigen::MatrixXd(0, n), {}};
    in.rM = {true, nr ? Eigen::MatrixXd(sys.reaction_M * phi) : Eigen::MatrixXd(0, n), {}};
    const Eigen::MatrixXd MPhi = sys.M * phi;
    in.u0 = MPhi.transpose() * u0;  // q = Φᵀ M u
    in.v0 = MPhi.transpose() * v0;
    in.name = fmt::format("modal coordinates ({} modes of K, M: the same equations in the eigenbasis)", n);
  } else if (form == S::Dense) {
    in.m.form = StepMatrices::Form::Dense;
    in.m.Kd = Eigen::MatrixXd(sys.K);
    in.m.Md = Eigen::MatrixXd(sys.M);
    if (modal_damping) {
      modal_damping_vectors(lambda, phi, sys.damping, in.m);
      in.m.MPhi = in.m.Md * in.m.Phi;
    }
    in.B = B;
    in.load = {true, Eigen::MatrixXd(sys.load_map), {}};
    in.output = {false, {}, sys.output.size() ? sys.output : SparseMatrix(0, n)};
    in.rK = {false, {}, nr ? sys.reaction_K : SparseMatrix(0, n)};
    in.rM = {false, {}, nr ? sys.reaction_M : SparseMatrix(0, n)};
    in.u0 = u0;
    in.v0 = v0;
    in.name = fmt::format("dense factorizations ({} coordinates)", n);
  } else {
    in.m.form = StepMatrices::Form::Sparse;
    in.m.Ks = sys.K;
    in.m.Ms = sys.M;
    if (modal_damping) {
      if (sys.damping.modal_modes < 1)
        bad("modal damping on a sparse system needs the number of modes it applies to (modal_modes)");
      ModalOptions mo;
      mo.n_modes = int(std::min<long>(sys.damping.modal_modes, n));
      mo.factorization = o.factorization;
      Modes modes;
      ModalSummary ms = ModalSolver(mo).solve(sys.K, sys.M, modes);
      if (!ms.converged) throw NumericalError("modes for the modal damping: " + ms.message);
      modal_damping_vectors(modes.eigenvalues, modes.shapes, sys.damping, in.m);
      in.m.MPhi = sys.M * in.m.Phi;
    }
    in.B = B;
    in.load = {false, {}, sys.load_map};
    in.output = {false, {}, sys.output.size() ? sys.output : SparseMatrix(0, n)};
    in.rK = {false, {}, nr ? sys.reaction_K : SparseMatrix(0, n)};
    in.rM = {false, {}, nr ? sys.reaction_M : SparseMatrix(0, n)};
    in.u0 = u0;
    in.v0 = v0;
    in.name = fmt::format("CHOLMOD factorizations ({} coordinates)", n);
  }
  summary.solver = in.name;
  return in;
}

struct State {
  double t = 0;
  Eigen::VectorXd u, v, a, p, c;  // p = F c(t) on the coordinates, c the channel values
  Eigen::VectorXd s, f;           // gap closures and forces
  std::vector<char> closed;
};

class Stepper {
 public:
  Stepper(const Internal& in, const TransientOptions& o, TransientSummary& sum, const LoadChannels* loads)
      : in_(in), o_(o), sum_(sum), loads_(loads) {
    alpha_ = o.method == TransientOptions::Method::HHT ? o.alpha : 0.0;
    beta_ = 0.25 * (1 - alpha_) * (1 - alpha_);
    gamma_ = 0.5 - alpha_;
  }

  void load_at(double t, Eigen::VectorXd& c, Eigen::VectorXd& p) const {
    if (loads_ && loads_->channels() > 0) {
      loads_->values(t, c);
      in_.load.apply(c, p);
    } else {
      c.resize(0);
      p = Eigen::VectorXd::Zero(in_.m.n);
    }
  }

  void gap_state(const Eigen::VectorXd& u, Eigen::VectorXd& s, Eigen::VectorXd& f, std::vector<char>& closed) const {
    s = in_.B.transpose() * u;
    f.resize(s.size());
    closed.resize(size_t(s.size()));
    for (long i = 0; i < s.size(); ++i) {
      f[i] = in_.laws[size_t(i)].force(s[i]);
      closed[size_t(i)] = in_.laws[size_t(i)].closed(s[i]) ? 1 : 0;
    }
  }

  // Factor of A for the step length h (h = 0: the static matrix K), with Z = A⁻¹ B.
  struct Factor {
    double h = -1;
    std::unique_ptr<EffectiveSolver> solver;
    Eigen::MatrixXd Z, BtZ;
  };

  const Factor& factor(double h) {
    if (nominal_ && nominal_->h == h) return *nominal_;
    for (auto& f : recent_)
      if (f->h == h) return *f;
    auto t0 = Clock::now();
    auto f = std::make_unique<Factor>();
    f->h = h;
    double cm = 0, cc = 0, ck = 1;
    if (h > 0) coefficients(h, cm, cc, ck);
    f->solver = std::make_unique<EffectiveSolver>(in_.m, cm, cc, ck, o_.factorization);
    if (!f->solver->ok())
      throw NumericalError(fmt::format("{} (step {:g})", f->solver->message(), h));
    f->Z = in_.B;
    if (f->Z.cols()) f->solver->solve(f->Z);
    f->BtZ = in_.B.transpose() * f->Z;
    ++sum_.factorizations;
    sum_.seconds["factorization"] += elapsed(t0);
    if (h == nominal_h_) {
      nominal_ = std::move(f);
      return *nominal_;
    }
    recent_.push_front(std::move(f));
    if (recent_.size() > 2) recent_.pop_back();
    return *recent_.front();
  }
  void set_nominal(double h) { nominal_h_ = h; }

  void coefficients(double h, double& cm, double& cc, double& ck) const {
    cm = 1.0 / (beta_ * h * h);
    cc = (1 + alpha_) * gamma_ / (beta_ * h);
    ck = 1 + alpha_;
  }

  // x <- S⁻¹ x with S = A + ck Σ k_i b_i b_iᵀ over the gaps with k_i > 0 (Woodbury).
  void solve_tangent(const Factor& F, double ck, const Eigen::VectorXd& s, Eigen::VectorXd& x) const {
    F.solver->solve(x);
    std::vector<long> act;
    for (long i = 0; i < s.size(); ++i)
      if (in_.laws[size_t(i)].tangent(s[i]) > 0) act.push_back(i);
    if (act.empty()) return;
    const long na = long(act.size());
    Eigen::MatrixXd cap(na, na);
    Eigen::VectorXd w(na);
    for (long a = 0; a < na; ++a) {
      for (long b = 0; b < na; ++b) cap(a, b) = F.BtZ(act[size_t(a)], act[size_t(b)]);
      cap(a, a) += 1.0 / (ck * in_.laws[size_t(act[size_t(a)])].tangent(s[act[size_t(a)]]));
      w[a] = in_.B.col(act[size_t(a)]).dot(x);
    }
    const Eigen::VectorXd z = cap.llt().solve(w);
    for (long a = 0; a < na; ++a) x.noalias() -= z[a] * F.Z.col(act[size_t(a)]);
  }

  // Internal force part C v + K u + g(u) written as M w(v) + K (u + β_K v) + B f.
  void internal_force(const Eigen::VectorXd& u, const Eigen::VectorXd& v, const Eigen::VectorXd& f,
                      Eigen::VectorXd& out) const {
    Eigen::VectorXd w, tmp;
    in_.m.w_of(v, w);
    in_.m.M_times(w, out);
    in_.m.K_times(u + in_.m.beta_k * v, tmp);
    out += tmp;
    out.noalias() += in_.B * f;
  }

  // Static equilibrium K u + g(u) = p at the state's time (Newton on the gap states).
  bool static_solve(State& st) {
    const Factor& F = factor(0.0);
    Eigen::VectorXd r, tmp;
    std::vector<char> used;
    for (int it = 0; it <= o_.max_iterations; ++it) {
      gap_state(st.u, st.s, st.f, st.closed);
      in_.m.K_times(st.u, r);
      r.noalias() += in_.B * st.f;
      r -= st.p;
      if (it > 0 && st.closed == used) return true;
      if (it == o_.max_iterations) break;
      Eigen::VectorXd dx = -r;
      solve_tangent(F, 1.0, st.s, dx);
      st.u += dx;
      used = st.closed;
    }
    return false;
  }

  // One implicit step of length h from `from`; false when Newton did not converge.
  bool step(const State& from, double h, State& to, int& iterations, double& residual) {
    const Factor& F = factor(h);
    double cm, cc, ck;
    coefficients(h, cm, cc, ck);
    const double al = alpha_;
    const Eigen::VectorXd ut = from.u + h * from.v + (0.5 - beta_) * h * h * from.a;
    const Eigen::VectorXd vt = from.v + (1 - gamma_) * h * from.a;
    to.t = from.t + h;
    load_at(to.t, to.c, to.p);
    Eigen::VectorXd r_old;
    if (al != 0) {
      internal_force(from.u, from.v, from.f, r_old);
      r_old = -al * (r_old - from.p);
    } else {
      r_old = Eigen::VectorXd::Zero(in_.m.n);
    }
    to.u = ut;
    std::vector<char> used;
    Eigen::VectorXd r, ma, fi;
    for (int it = 0;; ++it) {
      to.a = cm * (to.u - ut);
      to.v = vt + gamma_ * h * to.a;
      gap_state(to.u, to.s, to.f, to.closed);
      in_.m.M_times(to.a, ma);
      internal_force(to.u, to.v, to.f, fi);
      r = ma + (1 + al) * (fi - to.p) + r_old;
      if (it > 0 && to.closed == used) {
        iterations = it;
        // Force scale: inertia, internal and applied forces, and the momentum change per step
        // M v / h (the only non-zero one in free flight).
        Eigen::VectorXd mv;
        in_.m.M_times(to.v, mv);
        const double scale =
            std::max({ma.norm(), (1 + al) * fi.norm(), (1 + al) * to.p.norm(), mv.norm() / h, 1e-300});
        residual = r.norm() / scale;
        return true;
      }
      if (it == o_.max_iterations) {
        iterations = it;
        return false;
      }
      Eigen::VectorXd dx = -r;
      solve_tangent(F, ck, to.s, dx);
      to.u += dx;
      used = to.closed;
    }
  }

  // Earliest fraction θ ∈ (0, 1] of the step where a gap's state differs from its state at the
  // start, from the cubic Hermite interpolant of s through (s, ṡ) at both ends; -1 when none.
  // `per_gap` (optional) receives each gap's own first crossing (-1: none).
  double earliest_crossing(const State& a, const State& b, double h, std::vector<double>* per_gap = nullptr) const {
    const Eigen::VectorXd sd0 = in_.B.transpose() * a.v, sd1 = in_.B.transpose() * b.v;
    double best = -1;
    if (per_gap) per_gap->assign(size_t(a.s.size()), -1.0);
    for (long i = 0; i < a.s.size(); ++i) {
      const GapLaw& law = in_.laws[size_t(i)];
      const bool c0 = a.closed[size_t(i)] != 0;
      auto s_at = [&](double th) {
        const double t2 = th * th, t3 = t2 * th;
        return (2 * t3 - 3 * t2 + 1) * a.s[i] + (t3 - 2 * t2 + th) * h * sd0[i] + (-2 * t3 + 3 * t2) * b.s[i] +
               (t3 - t2) * h * sd1[i];
      };
      constexpr int samples = 16;
      double lo = 0;
      for (int k = 1; k <= samples; ++k) {
        const double th = double(k) / samples;
        const double sk = k == samples ? b.s[i] : s_at(th);
        if (law.closed(sk) != c0) {
          double hi = th;
          for (int it = 0; it < 50; ++it) {
            const double mid = 0.5 * (lo + hi);
            (law.closed(s_at(mid)) != c0 ? hi : lo) = mid;
          }
          if (best < 0 || hi < best) best = hi;
          if (per_gap) (*per_gap)[size_t(i)] = hi;
          break;
        }
        lo = th;
      }
    }
    return best;
  }

  double alpha() const { return alpha_; }

 private:
  const Internal& in_;
  const TransientOptions& o_;
  TransientSummary& sum_;
  const LoadChannels* loads_;
  double alpha_ = 0, beta_ = 0.25, gamma_ = 0.5;
  double nominal_h_ = -1;
  std::unique_ptr<Factor> nominal_;
  std::deque<std::unique_ptr<Factor>> recent_;
};

}  // namespace

TransientSummary integrate_transient(const TransientSystem& sys, const TransientOptions& o, ResponseHistory& hist) {
  const auto t_all = Clock::now();
  TransientSummary sum;
  for (const char* k : {"setup", "factorization", "newton", "events", "record", "total"}) sum.seconds[k] = 0;
  if (std::string e = o.validate(); !e.empty()) throw InputError("transient options: " + e);
  // The load's sampling must be resolved: no step may jump over a sample, and the record must
  // cover the run.
  double t_end = o.start_time;
  for (const auto& seg : o.segments) t_end += double(seg.steps) * seg.dt;
  if (sys.loads && sys.load_map.cols() > 0) {
    const double dt_load = sys.loads->sampling_interval();
    for (const auto& seg : o.segments)
      if (dt_load > 0 && seg.dt > dt_load * (1 + 1e-9))
        throw InputError(fmt::format("time step {:g} does not resolve the load's sampling interval {:g}: use a step "
                                     "of at most {:g} (the load is linear between samples)",
                                     seg.dt, dt_load, dt_load));
    if (t_end > sys.loads->end_time() * (1 + 1e-12) + 1e-12)
      throw InputError(fmt::format("the run ends at t = {:g} but the load record ends at {:g}", t_end,
                                   sys.loads->end_time()));
  }
  auto t0 = Clock::now();
  Internal in = prepare(sys, o, sum);
  Stepper st(in, o, sum, sys.loads.get());
  const long ng = in.B.cols();

  // Output layout: the initial state, then every NO-th step of each segment.
  long n_out = 1;
  for (const auto& seg : o.segments) n_out += seg.steps / seg.every;
  const long no = in.output.rows(), nr = in.rK.rows();
  hist = ResponseHistory{};
  hist.time.resize(n_out);
  hist.u.resize(n_out, no);
  hist.v.resize(n_out, no);
  hist.a.resize(n_out, no);
  hist.gap_force.resize(n_out, ng);
  hist.gap_closure.resize(n_out, ng);
  hist.reactions.resize(n_out, nr);
  long row = 0;
  auto record = [&](const State& s) {
    auto tr = Clock::now();
    Eigen::VectorXd y;
    hist.time[row] = s.t;
    if (no) {
      in.output.apply(s.u, y);
      hist.u.row(row) = y.transpose();
      in.output.apply(s.v, y);
      hist.v.row(row) = y.transpose();
      in.output.apply(s.a, y);
      hist.a.row(row) = y.transpose();
    }
    if (ng) {
      hist.gap_force.row(row) = s.f.transpose();
      hist.gap_closure.row(row) = s.s.transpose();
    }
    if (nr) {
      // r = R_K (u + β_K v) + R_M (a + w(v)) + R_gap f − R_load c
      Eigen::VectorXd w, r, tmp;
      in.m.w_of(s.v, w);
      in.rK.apply(s.u + in.m.beta_k * s.v, r);
      in.rM.apply(s.a + w, tmp);
      r += tmp;
      if (ng) r.noalias() += in.rgap * s.f;
      if (s.c.size()) r -= in.rload * s.c;
      hist.reactions.row(row) = r.transpose();
    }
    ++row;
    sum.seconds["record"] += elapsed(tr);
  };

  // Initial state.
  State cur;
  cur.t = o.start_time;
  cur.u = in.u0;
  cur.v = in.v0;
  st.load_at(cur.t, cur.c, cur.p);
  st.set_nominal(o.segments.front().dt);
  try {
    if (o.static_start) {
      cur.v.setZero();
      if (!st.static_solve(cur)) {
        sum.message = fmt::format("static equilibrium at t = {:g}: the gap states did not settle in {} iterations",
                                  cur.t, o.max_iterations);
        sum.failed_time = cur.t;
        sum.seconds["total"] = elapsed(t_all);
        return sum;
      }
      cur.a = Eigen::VectorXd::Zero(in.m.n);
    } else {
      // M a₀ = p₀ − C v₀ − K u₀ − g(u₀)
      st.gap_state(cur.u, cur.s, cur.f, cur.closed);
      Eigen::VectorXd fi;
      st.internal_force(cur.u, cur.v, cur.f, fi);
      Eigen::VectorXd r0 = cur.p - fi;
      if (in.m.form == StepMatrices::Form::Modal) {
        cur.a = r0;
      } else {
        const SparseMatrix Ms = in.m.form == StepMatrices::Form::Sparse ? in.m.Ms : SparseMatrix(in.m.Md.sparseView());
        Factorization mf;
        if (mf.factorize(Ms, o.factorization).ok) {
          cur.a = mf.solve(r0);
        } else if (is_diagonal(Ms)) {
          // Lumped mass with massless DOFs (shell rotations): a₀ on the DOFs with mass.
          cur.a = Eigen::VectorXd::Zero(in.m.n);
          for (long k = 0; k < in.m.n; ++k)
            if (Ms.coeff(k, k) > 0) cur.a[k] = r0[k] / Ms.coeff(k, k);
          sum.warnings.push_back("mass matrix is singular (massless DOFs): initial acceleration from the DOFs with mass");
        } else {
          cur.a = Eigen::VectorXd::Zero(in.m.n);
          sum.warnings.push_back("mass matrix is singular: initial acceleration taken as zero");
        }
      }
    }
  } catch (const NumericalError& e) {
    sum.message = e.what();
    sum.seconds["total"] = elapsed(t_all);
    return sum;
  }
  st.gap_state(cur.u, cur.s, cur.f, cur.closed);
  sum.seconds["setup"] = elapsed(t0) - sum.seconds["factorization"];
  record(cur);

  long total_steps = 0;
  for (const auto& seg : o.segments) total_steps += seg.steps;
  double seg_t0 = cur.t;
  State trial, best;
  try {
    for (const auto& seg : o.segments) {
      const double h = seg.dt;
      st.set_nominal(h);
      const double tol = o.event_tolerance * h;
      for (long k = 1; k <= seg.steps; ++k) {
        const double target = seg_t0 + double(k) * h;
        while (cur.t < target - 0.5 * tol) {
          double h_try = target - cur.t;
          // Steps of nominal length reuse its factor: target − t differs from h by round-off only.
          if (std::abs(h_try - h) <= 1e-9 * h) h_try = h;
          int cuts = 0, bisections = 0;
          while (true) {
            auto tn = Clock::now();
            int iters = 0;
            double res = 0;
            const bool conv = st.step(cur, h_try, trial, iters, res);
            sum.newton_iterations += iters;
            sum.max_iterations_used = std::max<long>(sum.max_iterations_used, iters);
            sum.seconds["newton"] += elapsed(tn);
            if (!conv && bisections < o.max_bisections) {
              // Gap states that keep flipping (contact chatter within one step): halve the step.
              h_try *= 0.5;
              ++bisections;
              ++sum.bisections;
              continue;
            }
            if (!conv) {
              std::string which;
              for (long i = 0; i < ng; ++i)
                if (trial.closed[size_t(i)] != cur.closed[size_t(i)])
                  which += (which.empty() ? "" : ", ") + std::to_string(sys.gaps[size_t(i)].id);
              sum.message = fmt::format(
                  "Newton on the gap states did not converge in {} iterations at t = {:.6g} (step {:g} after {} "
                  "bisections{}): reduce the time step or raise the iteration limit (TSTEPNL MAXITER)",
                  o.max_iterations, trial.t, h_try, bisections, which.empty() ? "" : "; gaps changing state: " + which);
              sum.failed_time = trial.t;
              sum.seconds["total"] = elapsed(t_all);
              return sum;
            }
            sum.max_residual = std::max(sum.max_residual, res);
            if (!o.locate_events || ng == 0 || cuts >= o.max_cuts) break;
            auto te = Clock::now();
            const double th = st.earliest_crossing(cur, trial, h_try);
            sum.seconds["events"] += elapsed(te);
            if (th < 0) break;
            const double tau = th * h_try;
            if (tau <= tol || tau >= h_try - tol) break;
            h_try = tau;  // cut at the contact instant and solve again
            ++cuts;
          }
          std::vector<double> theta;
          if (ng) st.earliest_crossing(cur, trial, h_try, &theta);
          for (long i = 0; i < ng; ++i)
            if (trial.closed[size_t(i)] != cur.closed[size_t(i)]) {
              ++sum.events;
              // The instant where the interpolated closure crosses U0 (the step's end when the
              // crossing lies at it, as after a cut).
              const double th = theta[size_t(i)] >= 0 ? theta[size_t(i)] : 1.0;
              hist.event_times.push_back(cur.t + th * h_try);
              hist.event_gaps.push_back(int(i));
              hist.event_closed.push_back(trial.closed[size_t(i)]);
            }
          const bool last = h_try >= target - cur.t - 0.5 * tol;
          if (!last) ++sum.cut_steps;
          std::swap(cur, trial);
          if (last) cur.t = target;
        }
        ++sum.steps;
        if (k % seg.every == 0) record(cur);
        if (o.progress) o.progress(sum.steps, total_steps);
      }
      seg_t0 = cur.t;
    }
  } catch (const NumericalError& e) {
    sum.message = e.what();
    sum.failed_time = cur.t;
    sum.seconds["total"] = elapsed(t_all);
    return sum;
  }
  sum.ok = true;
  sum.seconds["total"] = elapsed(t_all);
  return sum;
}

}  // namespace flexrom::core
