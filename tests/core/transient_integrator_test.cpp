// Transient integrator with gaps (transient_integrator.h) against exact solutions and invariants:
// the mass between two symmetric gaps (free play 2δ) with an initial velocity, whose motion is
// exactly piecewise (free flight at v₀ over 2δ, half a sine of ω = √(k/m) in contact); δ → 0
// (the closed linear oscillator); a gap wider than the motion (free flight, no force); energy
// conservation of Newmark's rule (undamped), its convergence order, HHT's dissipation; the three
// linear-algebra forms (modal, dense, sparse) on one system; Woodbury against refactorization.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flexrom/core/transient_integrator.h"

namespace flexrom::core {
namespace {

constexpr double kPi = std::numbers::pi;

SparseMatrix diag(std::initializer_list<double> v) {
  SparseMatrix A(long(v.size()), long(v.size()));
  long i = 0;
  for (double x : v) {
    if (x != 0) A.insert(i, i) = x;
    ++i;
  }
  A.makeCompressed();
  return A;
}

// One DOF of mass m between an upper gap (s = u) and a lower one (s = −u), both opening δ,
// closed stiffness k, open stiffness 0, starting at u = 0 with velocity v₀.
TransientSystem clearance_oscillator(double m, double k, double delta, double v0, double k_linear = 0) {
  TransientSystem s;
  s.K = diag({k_linear});
  s.M = diag({m});
  for (int side : {1, -1}) {
    TransientSystem::Gap g;
    g.id = side > 0 ? 1 : 2;
    g.law = {delta, 0, k, 0};
    g.b = {{0, double(side)}};
    s.gaps.push_back(g);
  }
  s.load_map = SparseMatrix(1, 0);
  s.u0 = Eigen::VectorXd::Zero(1);
  s.v0 = Eigen::VectorXd::Constant(1, v0);
  s.output = diag({1});
  return s;
}

TransientOptions steps(double dt, long n, TransientOptions::Method method = TransientOptions::Method::Newmark) {
  TransientOptions o;
  o.method = method;
  o.segments = {{n, dt, 1}};
  return o;
}

// Gap energy Σ Π_i + kinetic energy at every output step.
Eigen::VectorXd energy(const TransientSystem& s, const ResponseHistory& h, double m) {
  Eigen::VectorXd e(h.time.size());
  for (long r = 0; r < h.time.size(); ++r) {
    double E = 0.5 * m * h.v(r, 0) * h.v(r, 0);
    for (size_t g = 0; g < s.gaps.size(); ++g) E += s.gaps[g].law.energy(h.gap_closure(r, long(g)));
    e[r] = E;
  }
  return e;
}

TEST(ClearanceOscillator, ContactInstantsPeriodAndPeakForceAgainstExactPiecewiseSolution) {
  const double m = 2.0, k = 800.0, delta = 0.01, v0 = 0.5;
  const double w = std::sqrt(k / m);  // 20 rad/s
  const double t_free = 2 * delta / v0, t_contact = kPi / w;
  const double period = 2 * t_free + 2 * t_contact;  // 0.394 s
  const double peak = k * v0 / w;                    // 20 N
  const double dt = period / 2000;
  const long n = long(std::ceil(3.2 * period / dt));
  TransientSystem s = clearance_oscillator(m, k, delta, v0);
  ResponseHistory h;
  TransientSummary sum = integrate_transient(s, steps(dt, n), h);
  ASSERT_TRUE(sum.ok) << sum.message;
  // Exact event sequence: close upper at δ/v₀, open after π/ω, close lower 2δ/v₀ later, ...
  std::vector<double> exact;
  double t = 0.5 * t_free;
  for (int c = 0; c < 6; ++c) {
    exact.push_back(t);  // closes
    t += t_contact;
    exact.push_back(t);  // opens
    t += t_free;
  }
  ASSERT_GE(h.event_times.size(), exact.size());
  double worst = 0;
  for (size_t i = 0; i < exact.size(); ++i) {
    const double err = std::abs(h.event_times[i] - exact[i]) / period;
    worst = std::max(worst, err);
    EXPECT_EQ(h.event_closed[i], i % 2 == 0 ? 1 : 0) << "event " << i;
    EXPECT_EQ(h.event_gaps[i], (i / 2) % 2 == 0 ? 0 : 1) << "event " << i;
  }
  printf("contact instants: worst |t - t_exact| / period = %.2e over %zu events (%ld steps, %ld cut)\n", worst,
         exact.size(), sum.steps, sum.cut_steps);
  EXPECT_LT(worst, 1e-3);
  // Period: between the first and the fifth closing of the upper gap (events 0, 4, 8).
  const double T1 = h.event_times[4] - h.event_times[0], T2 = h.event_times[8] - h.event_times[4];
  printf("period: exact %.6f s, flexrom %.6f and %.6f s (errors %.2e, %.2e)\n", period, T1, T2,
         T1 / period - 1, T2 / period - 1);
  EXPECT_NEAR(T1 / period, 1.0, 1e-3);
  EXPECT_NEAR(T2 / period, 1.0, 1e-3);
  const double fmax = h.gap_force.col(0).maxCoeff(), fmax2 = h.gap_force.col(1).maxCoeff();
  printf("peak gap force: exact %.6f N, upper %.6f, lower %.6f (errors %.2e, %.2e)\n", peak, fmax, fmax2,
         fmax / peak - 1, fmax2 / peak - 1);
  EXPECT_NEAR(fmax / peak, 1.0, 1e-3);
  EXPECT_NEAR(fmax2 / peak, 1.0, 1e-3);
  EXPECT_LT(h.gap_force.minCoeff(), 1e-12);  // never in tension (KB = 0)
}

TEST(ClearanceOscillator, WithoutEventLocationContactTimingIsFirstOrder) {
  // The same run without cutting steps: the contact instants are then only known to the step, an
  // error that falls like h (so event location is what makes the 0.1 % above possible at this h).
  const double m = 2.0, k = 800.0, delta = 0.01, v0 = 0.5;
  const double w = std::sqrt(k / m), period = 4 * delta / v0 + 2 * kPi / w;
  auto peak_error = [&](double dt, bool locate) {
    TransientSystem s = clearance_oscillator(m, k, delta, v0);
    TransientOptions o = steps(dt, long(std::ceil(2 * period / dt)));
    o.locate_events = locate;
    ResponseHistory h;
    EXPECT_TRUE(integrate_transient(s, o, h).ok);
    return std::abs(h.gap_force.maxCoeff() / (k * v0 / w) - 1);
  };
  const double dt = period / 300;
  const double with = peak_error(dt, true), without = peak_error(dt, false);
  printf("peak force error at period/300: with event location %.2e, without %.2e\n", with, without);
  EXPECT_LT(with, without);
}

TEST(ClearanceOscillator, ZeroOpeningIsTheClosedLinearOscillator) {
  // δ → 0: the two gaps together are a spring k in both directions; compare with the linear
  // system integrated by the same rule (difference from the cut steps only: O(h²) of the period).
  const double m = 2.0, k = 800.0, v0 = 0.5, dt = 1e-4;
  const long n = 4000;
  ResponseHistory hg, hl;
  TransientSystem gaps = clearance_oscillator(m, k, 1e-12, v0);
  ASSERT_TRUE(integrate_transient(gaps, steps(dt, n), hg).ok);
  TransientSystem lin = clearance_oscillator(m, k, 1e-12, v0, k);
  lin.gaps.clear();
  ASSERT_TRUE(integrate_transient(lin, steps(dt, n), hl).ok);
  const double amp = v0 / std::sqrt(k / m);
  const double diff = (hg.u - hl.u).cwiseAbs().maxCoeff() / amp;
  printf("delta -> 0: max |u_gap - u_linear| / amplitude = %.2e\n", diff);
  EXPECT_LT(diff, 1e-4);
  // and both follow the exact u = (v₀/ω) sin ωt to Newmark's period error (ωh)²/12 per radian.
  const double w = std::sqrt(k / m);
  double err = 0;
  for (long r = 0; r < hl.time.size(); ++r) err = std::max(err, std::abs(hl.u(r, 0) - amp * std::sin(w * hl.time[r])));
  EXPECT_LT(err / amp, 2 * (w * dt) * (w * dt) / 12 * w * hl.time[hl.time.size() - 1] + 1e-12);
}

TEST(ClearanceOscillator, GapWiderThanTheMotionCarriesNoLoad) {
  const double m = 2.0, k = 800.0, v0 = 0.5, dt = 1e-3;
  TransientSystem s = clearance_oscillator(m, k, 1.0, v0);  // flight over 1 s covers 0.5 < δ
  ResponseHistory h;
  TransientSummary sum = integrate_transient(s, steps(dt, 1000), h);
  ASSERT_TRUE(sum.ok);
  EXPECT_EQ(sum.events, 0);
  EXPECT_EQ(h.gap_force.cwiseAbs().maxCoeff(), 0.0);
  const long last = h.time.size() - 1;
  EXPECT_NEAR(h.u(last, 0), v0 * h.time[last], 1e-12);  // free flight
}

TEST(ClearanceOscillator, UndampedEnergyIsConservedToTheIntegratorsOrder) {
  // Newmark's average acceleration rule conserves energy exactly on a linear undamped system;
  // with gaps what remains is the error at the contact instants, which must fall at least like
  // h² (second order). HHT-α dissipates: its energy never rises.
  const double m = 2.0, k = 800.0, delta = 0.01, v0 = 0.5;
  const double period = 4 * delta / v0 + 2 * kPi / std::sqrt(k / m);
  auto drift = [&](double dt) {
    TransientSystem s = clearance_oscillator(m, k, delta, v0);
    ResponseHistory h;
    EXPECT_TRUE(integrate_transient(s, steps(dt, long(std::ceil(5 * period / dt))), h).ok);
    const Eigen::VectorXd e = energy(s, h, m);
    return (e.array() - e[0]).abs().maxCoeff() / e[0];
  };
  const double d1 = drift(period / 200), d2 = drift(period / 400);
  printf("energy drift over 5 periods: %.2e at period/200, %.2e at period/400 (ratio %.2f)\n", d1, d2, d1 / d2);
  EXPECT_LT(d1, 1e-4);
  EXPECT_TRUE(d2 < 1e-12 || d1 / d2 > 3.5) << "order below 2";

  TransientSystem s = clearance_oscillator(m, k, delta, v0);
  ResponseHistory h;
  ASSERT_TRUE(integrate_transient(s, steps(period / 50, 250, TransientOptions::Method::HHT), h).ok);
  const Eigen::VectorXd e = energy(s, h, m);
  // (HHT's energy is not monotone step by step: its algorithmic energy is, the physical one
  // oscillates about it; over the record it falls, and more with a larger |α|.)
  TransientSystem s2 = clearance_oscillator(m, k, delta, v0);
  ResponseHistory h2;
  TransientOptions o2 = steps(period / 50, 250, TransientOptions::Method::HHT);
  o2.alpha = -0.2;
  ASSERT_TRUE(integrate_transient(s2, o2, h2).ok);
  const Eigen::VectorXd e2 = energy(s2, h2, m);
  printf("HHT-alpha, period/50, after 5 periods: energy %.4f of the initial (alpha -0.05), %.4f (alpha -0.2)\n",
         e[e.size() - 1] / e[0], e2[e2.size() - 1] / e2[0]);
  EXPECT_LT(e[e.size() - 1], e[0]);
  EXPECT_LT(e2[e2.size() - 1], e[e.size() - 1]);
}

// A chain of masses and springs with a gap at one end, a sampled load and Rayleigh damping:
// the modal, dense and sparse forms must give the same history.
TransientSystem chain(long n) {
  TransientSystem s;
  std::vector<Eigen::Triplet<double, long>> tk, tm;
  for (long i = 0; i < n; ++i) {
    tm.emplace_back(i, i, 1.0 + 0.1 * double(i % 3));
    tk.emplace_back(i, i, 2000.0);
    if (i + 1 < n) {
      tk.emplace_back(i, i + 1, -1000.0);
      tk.emplace_back(i + 1, i, -1000.0);
    }
  }
  s.K.resize(n, n);
  s.M.resize(n, n);
  s.K.setFromTriplets(tk.begin(), tk.end());
  s.M.setFromTriplets(tm.begin(), tm.end());
  s.damping.mass = 0.5;
  s.damping.stiffness = 1e-4;
  TransientSystem::Gap g;
  g.id = 7;
  g.law = {0.002, 0, 5e4, 10.0};
  g.b = {{n - 1, 1.0}};
  s.gaps.push_back(g);
  s.load_map = SparseMatrix(n, 1);
  s.load_map.insert(n / 2, 0) = 1.0;
  const long nt = 401;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(nt, 0, 0.4);
  Eigen::MatrixXd c(1, nt);
  for (long k = 0; k < nt; ++k) c(0, k) = 20 * std::sin(2 * kPi * 7 * t[k]) + 5 * std::sin(2 * kPi * 23 * t[k]);
  s.loads = std::make_shared<SampledChannels>(t, c);
  s.output = SparseMatrix(1, n);
  s.output.insert(0, n - 1) = 1.0;
  s.reaction_K = SparseMatrix(1, n);
  s.reaction_K.insert(0, 0) = -1000.0;  // force in the spring to ground at the first mass
  s.reaction_M = SparseMatrix(1, n);
  return s;
}

TEST(TransientForms, ModalDenseAndSparseGiveTheSameHistory) {
  TransientSystem s = chain(12);
  TransientOptions o = steps(1e-3, 400, TransientOptions::Method::HHT);
  // Without cut steps every form takes the same steps: the results then differ by round-off only.
  // (With cuts a crossing located 1e-15 apart can decide whether a sub-step of 1e-6 h is taken,
  // which changes the result by the integration error of such a step, not by round-off.)
  o.locate_events = false;
  ResponseHistory h[3];
  const TransientOptions::Solver forms[3] = {TransientOptions::Solver::Modal, TransientOptions::Solver::Dense,
                                             TransientOptions::Solver::Sparse};
  for (int f = 0; f < 3; ++f) {
    o.solver = forms[f];
    TransientSummary sum = integrate_transient(s, o, h[f]);
    ASSERT_TRUE(sum.ok) << sum.message;
    EXPECT_GT(sum.events, 2);
    printf("%s: %ld events, %ld factorizations, %ld halved steps, %ld Newton iterations\n", sum.solver.c_str(),
           sum.events, sum.factorizations, sum.bisections, sum.newton_iterations);
  }
  // Same equations in another basis: agreement to round-off amplified by the event location
  // (a crossing located 1e-15 earlier moves nothing measurable): 1e-9 of the peak.
  const double scale = h[0].u.cwiseAbs().maxCoeff(), fscale = h[0].gap_force.cwiseAbs().maxCoeff();
  for (int f = 1; f < 3; ++f) {
    EXPECT_LT((h[f].u - h[0].u).cwiseAbs().maxCoeff(), 1e-9 * scale);
    EXPECT_LT((h[f].gap_force - h[0].gap_force).cwiseAbs().maxCoeff(), 1e-9 * fscale);
    EXPECT_LT((h[f].reactions - h[0].reactions).cwiseAbs().maxCoeff(), 1e-9 * h[0].reactions.cwiseAbs().maxCoeff());
  }
}

TEST(TransientForms, ModalDampingOnASparseSystemMatchesTheDenseForm) {
  TransientSystem s = chain(10);
  s.damping = {};
  s.damping.modal_ratio = 0.03;
  s.damping.modal_modes = 10;  // all of them, so that the forms agree exactly
  TransientOptions o = steps(1e-3, 400);
  o.locate_events = false;  // same steps in both forms (see above)
  ResponseHistory hm, hs;
  o.solver = TransientOptions::Solver::Modal;
  ASSERT_TRUE(integrate_transient(s, o, hm).ok);
  o.solver = TransientOptions::Solver::Sparse;
  TransientSummary sum = integrate_transient(s, o, hs);
  ASSERT_TRUE(sum.ok) << sum.message;
  EXPECT_LT((hs.u - hm.u).cwiseAbs().maxCoeff(), 1e-8 * hm.u.cwiseAbs().maxCoeff());
}

TEST(TransientErrors, StepLongerThanTheLoadSamplingIsBadInput) {
  TransientSystem s = chain(4);
  EXPECT_THROW(integrate_transient(s, steps(2e-3, 100), *std::make_unique<ResponseHistory>()), InputError);
  EXPECT_THROW(integrate_transient(s, steps(1e-3, 500), *std::make_unique<ResponseHistory>()), InputError)
      << "run longer than the load record";
}

TEST(TransientErrors, NewtonThatCannotSettleIsReportedNotAccepted) {
  // A constant force drives the mass into the gap. At the step where it arrives, Newmark's
  // predictor u₀ + h v₀ + h²/4 a₀ stops short of U0 while the open solution (h²/2 a) passes it:
  // the state must change once, which one Newton update cannot confirm. With MAXITER = 1 and no
  // halving that is a failure, reported with where it happened; halving the step (MAXBIS) then
  // lets the run go on.
  TransientSystem s = clearance_oscillator(2.0, 800.0, 0.01235, 0.0);
  s.gaps.pop_back();  // the upper gap only
  s.load_map = SparseMatrix(1, 1);
  s.load_map.insert(0, 0) = 1.0;
  s.loads = std::make_shared<SampledChannels>(Eigen::Vector2d(0.0, 1.0), Eigen::RowVector2d(20.0, 20.0));
  TransientOptions o = steps(0.01, 10);
  o.max_iterations = 1;
  o.max_bisections = 0;
  ResponseHistory h;
  TransientSummary sum = integrate_transient(s, o, h);
  EXPECT_FALSE(sum.ok);
  EXPECT_NE(sum.message.find("did not converge"), std::string::npos) << sum.message;
  EXPECT_NEAR(sum.failed_time, 0.05, 1e-12);
  printf("%s\n", sum.message.c_str());
  o.max_bisections = 5;
  sum = integrate_transient(s, o, h);
  EXPECT_TRUE(sum.ok) << sum.message;
  EXPECT_GT(sum.bisections, 0);
}

TEST(TransientForms, StaticStartIsInEquilibrium) {
  // Static start: K u + g(u) = p(0) with the gap closed by the load; the first steps then stay put.
  TransientSystem s = chain(6);
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(3, 0, 0.2);
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(1, 3, 30.0);
  s.loads = std::make_shared<SampledChannels>(t, c);
  s.load_map = SparseMatrix(6, 1);
  s.load_map.insert(5, 0) = 1.0;
  TransientOptions o = steps(1e-3, 100);
  o.static_start = true;
  ResponseHistory h;
  ASSERT_TRUE(integrate_transient(s, o, h).ok);
  EXPECT_GT(h.gap_force(0, 0), 0.0);  // closed by the load
  EXPECT_LT((h.u.row(h.time.size() - 1) - h.u.row(0)).cwiseAbs().maxCoeff(), 1e-12 * h.u.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace flexrom::core
