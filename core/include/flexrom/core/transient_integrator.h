#pragma once
// core::integrate_transient: implicit direct time integration of M ü + C u̇ + K u + Σ F_i(s_i) b_i
// = F c(t) with gap elements (METHODS.md §7; gap law §6, gap_element.h).
//
// Method. Newmark average acceleration (β = 1/4, γ = 1/2: unconditionally stable, second order,
// no numerical damping, energy-conserving on a linear undamped system), or HHT-α (Hilber–Hughes–
// Taylor, α ∈ [−1/3, 0], β = (1 − α)²/4, γ = 1/2 − α: second order, damps the response above
// about 1/(2h) Hz, which the residual vectors of a reduced model and contact chatter excite):
//   M a₁ + (1 + α)(C v₁ + K u₁ + g(u₁) − p₁) − α (C v₀ + K u₀ + g(u₀) − p₀) = 0,
//   u₁ = ũ + β h² a₁,  v₁ = ṽ + γ h a₁,  ũ = u₀ + h v₀ + (½ − β) h² a₀,  ṽ = v₀ + (1 − γ) h a₀,
// g(u) = Σ F_i(b_iᵀu) b_i. α = 0 is Newmark's rule.
//
// Gaps. Newton on u₁ with the piecewise-linear tangent S = M/(βh²) + (1+α)γ/(βh) C + (1+α)(K + Σ
// k_i b_i b_iᵀ), k_i = KA closed or KB open. On a piecewise-linear law Newton is an active-set
// iteration: it has converged (exactly, up to round-off) when the states at the new iterate are
// the ones its tangent assumed. A state pattern that keeps changing (contact chatter within the
// step) halves the step, up to max_bisections times (Nastran's MAXBIS); after that it is a
// failure reported in the summary (ok = false), never a silently accepted step.
//
// Contact instants. After each converged step the closure s(t) of every gap is interpolated
// within the step by the cubic Hermite polynomial through (s, ṡ) at both ends; where it crosses
// U0 the step is cut there and the two parts are integrated separately, so that every open/close
// instant is a step boundary (to the cubic's accuracy, refined by re-solving the cut step) rather
// than an O(h) error in the contact timing, impulse and peak force.
//
// Factorizations. The gap stiffness is applied as a low-rank (Woodbury) update of the factor of
// the gap-free effective matrix A = M/(βh²) + (1+α)γ/(βh) C + (1+α)K, not by refactorizing per
// gap-state pattern: with Z = A⁻¹B (B the gap vectors, one solve each when A is factorized),
//   S⁻¹ r = A⁻¹ r − Z_c (D_c⁻¹ + B_cᵀ Z_c)⁻¹ B_cᵀ A⁻¹ r      (c: gaps with k_i > 0, D = (1+α) diag k_i)
// which is exact, costs one solve and an n_c × n_c system per Newton iteration, and needs one
// factorization per step length whatever the number of gaps and patterns (a cache per pattern
// would need up to 2^gaps factorizations per step length, and every cut step has its own length).
// Factors are kept for the nominal step and the two most recent cut lengths.
//
// Linear algebra. A small system whose mass matrix is positive definite (n ≤ modal_limit: reduced
// models) is integrated in the coordinates of its own undamped modes (gaps at their open
// stiffness excluded), where K, M and the Rayleigh or modal damping are diagonal and a new step
// length costs nothing: this is the same equation in another basis (all n modes kept), not a
// truncation. Otherwise dense (n ≤ modal_limit) or CHOLMOD (sparse) factorizations of A are used;
// modal damping on a sparse system is applied on its lowest modes as a low-rank term inside the
// factor's solve (Woodbury again).
#include <Eigen/Dense>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "flexrom/core/dynamic_cards.h"
#include "flexrom/core/factorization.h"
#include "flexrom/core/gap_element.h"
#include "flexrom/core/structural_matrices.h"

namespace flexrom::core {

// The time functions of a load p(t) = F c(t): c(t) has one value per channel (F's columns).
class LoadChannels {
 public:
  virtual ~LoadChannels() = default;
  virtual long channels() const = 0;
  virtual void values(double t, Eigen::VectorXd& c) const = 0;  // c.size() == channels()
  // Sampled input: the interval between samples (a time step above it does not resolve the
  // load); 0 when the functions are analytic.
  virtual double sampling_interval() const { return 0; }
  // Last time at which the channels are defined (infinity when analytic).
  virtual double end_time() const;
};

// Channels sampled at `times` (ascending), linear between samples (the load the exact modal
// recurrence and the trapezoidal rule both assume); an error beyond the record.
class SampledChannels : public LoadChannels {
 public:
  SampledChannels(Eigen::VectorXd times, Eigen::MatrixXd samples);  // samples: channels × times
  long channels() const override { return samples_.rows(); }
  void values(double t, Eigen::VectorXd& c) const override;
  double sampling_interval() const override { return interval_; }
  double end_time() const override { return times_[times_.size() - 1]; }

 private:
  Eigen::VectorXd times_;
  Eigen::MatrixXd samples_;
  double interval_ = 0;
};

// One function per channel.
class FunctionChannels : public LoadChannels {
 public:
  explicit FunctionChannels(std::vector<std::function<double(double)>> f, double interval = 0)
      : f_(std::move(f)), interval_(interval) {}
  long channels() const override { return long(f_.size()); }
  void values(double t, Eigen::VectorXd& c) const override;
  double sampling_interval() const override { return interval_; }

 private:
  std::vector<std::function<double(double)>> f_;
  double interval_ = 0;
};

struct TransientDamping {
  double mass = 0, stiffness = 0;  // Rayleigh: C = mass M + stiffness K (Nastran ALPHA1, ALPHA2; G/W3 adds to stiffness)
  double modal_ratio = 0;          // ζ on the undamped modes of (K, M): C = M Φ diag(2ζω) Φᵀ M
  int modal_modes = 0;             // lowest modes that get ζ (0: all; required > 0 on a sparse system)
  bool any() const { return mass != 0 || stiffness != 0 || modal_ratio != 0; }
};

// The equations on n solve coordinates (an a-set, or reduced coordinates) and what to record.
struct TransientSystem {
  SparseMatrix K, M;  // symmetric, full storage
  TransientDamping damping;
  struct Gap {
    int id = 0;
    GapLaw law;
    std::vector<std::pair<long, double>> b;  // s = Σ b_k u_k
  };
  std::vector<Gap> gaps;
  SparseMatrix load_map;  // n × channels
  std::shared_ptr<const LoadChannels> loads;
  Eigen::VectorXd u0, v0;  // initial displacement and velocity (empty: zero)
  // Recorded each output step: output u, v, a (rows: linear functionals of u), and the constraint
  // forces r = R_K u + R_M a + R_C v + R_gap f_gap − R_load c(t), with R_C from the damping
  // (mass R_M + stiffness R_K, and R_M Φ D Φᵀ M for modal damping).
  SparseMatrix output;          // n_out × n
  SparseMatrix reaction_K, reaction_M;  // n_r × n
  Eigen::MatrixXd reaction_gap;         // n_r × gaps
  SparseMatrix reaction_load;           // n_r × channels
  long size() const { return K.rows(); }
};

struct TransientOptions {
  enum class Method { Newmark, HHT };
  Method method = Method::Newmark;
  double alpha = -0.05;  // HHT α (method HHT); −0.05: CalculiX's default, little damping below 1/(10h) Hz
  std::vector<TimeStepControl::Segment> segments;  // (steps, dt, output every) in sequence
  double start_time = 0;
  int max_iterations = 10;        // Newton iterations per step (TSTEPNL MAXITER)
  int max_bisections = 5;         // halvings of a step whose gap states do not settle (TSTEPNL MAXBIS)
  bool locate_events = true;      // cut steps at gap open/close instants
  int max_cuts = 12;              // re-solves per step for the contact instants
  double event_tolerance = 1e-9;  // crossings within this fraction of a step from its ends are not cut
  // Start: from the initial conditions (TIC, a₀ from M a₀ = p₀ − C v₀ − K u₀ − g(u₀)), or from the
  // static equilibrium under p(t₀) with the gaps (v₀ = 0, a₀ = 0), so that a suddenly applied mean
  // load does not start a transient.
  bool static_start = false;
  enum class Solver { Automatic, Modal, Dense, Sparse };
  Solver solver = Solver::Automatic;
  long modal_limit = 2500;        // Automatic: modal (or dense) coordinates up to this size
  FactorizationOptions factorization;
  std::function<void(long step, long total)> progress;  // each nominal step; empty = quiet
  std::string validate() const;   // "" when valid
};

struct TransientSummary {
  bool ok = false;
  std::string message;
  std::string solver;           // "modal coordinates (n)", "dense", "CHOLMOD"
  long steps = 0;               // nominal steps taken
  long cut_steps = 0;           // extra sub-steps from contact instants
  long bisections = 0;          // steps halved because Newton did not settle
  long newton_iterations = 0;
  long factorizations = 0;
  long events = 0;              // gap open/close transitions
  long max_iterations_used = 0;
  double failed_time = 0;
  double max_residual = 0;      // ‖r‖ / (‖p‖ + ‖M a‖ + ‖K u‖) at convergence, worst step
  std::vector<std::string> warnings;
  // Wall time per phase: setup (modal transform, initial state), factorization, newton (solves and
  // residuals), events (location), record, total.
  std::map<std::string, double> seconds;
  std::string report() const;
};

struct ResponseHistory {
  Eigen::VectorXd time;               // output steps
  Eigen::MatrixXd u, v, a;            // steps × outputs
  Eigen::MatrixXd gap_force;          // steps × gaps (positive in compression)
  Eigen::MatrixXd gap_closure;        // steps × gaps (s)
  Eigen::MatrixXd reactions;          // steps × reaction rows
  std::vector<double> event_times;    // every open/close instant (end of the sub-step)
  std::vector<int> event_gaps;        // gap index of each event
  std::vector<int> event_closed;      // 1 closing, 0 opening
};

// Throws InputError for an inconsistent system or a step that does not resolve a sampled load;
// numerical failures (no Newton convergence, singular matrix) come back in the summary.
TransientSummary integrate_transient(const TransientSystem& system, const TransientOptions& options,
                                     ResponseHistory& history);

}  // namespace flexrom::core
