// flexrom_bench_modes: times flexrom's SOL 103 path on one deck and exports the a-set matrices
// so that other eigensolvers can be timed on exactly the same K and M.
//
//   flexrom_bench_modes DECK.bdf [--h5 OUT.h5] [--modes N] [--ncv N] [--tol T]
//                       [--method default|lanczos|block] [--block-size B] [--basis-size M]
//                       [--shift S] [--progress] [--lower-bound] [--ordering default|amd|metis|nesdis]
//                       [--solve-threads N]   (1: CHOLMOD's own solve)
//                       [--factor-threads N]  (1: CHOLMOD's own numeric factorization)
//
// Steps, each timed on a steady clock:
//   read      read_model (lexing, cross-references)            - reported, not compared
//   assemble  assemble() + apply_constraints() (SPC of the case control)
//   modes     ModalSolver with default options (N modes: EIGRL ND unless --modes),
//             split into the CHOLMOD factorization of K − σM and the Lanczos part
//   export    the a-set K and M (full symmetric storage, CSC) to HDF5   - not timed in the table
//   lower bound (--lower-bound, after the timed part): K − σM factorized again, and as many random
//             right-hand sides as the eigensolver solved (operator_solves), solved in blocks of up
//             to 64 columns: lower_bound_seconds = factor_seconds + that solve time, the cost of
//             "one factorization plus the solves it needs, done as wide blocks" (tools/bench/README.md)
// stdout: one JSON object (shift, times, operator solves, frequencies, peak RSS).
// --method and the block fields of the summary are used when the core has them (ModalOptions::
// Method, ModalSummary::method/block_solves/operator_seconds); older cores run their only
// method, Spectra's Lanczos, and the program says so.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "flexrom/core/analysis.h"
#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/factorization.h"
#include "flexrom/core/hdf5_io.h"
#include "flexrom/core/modal_solver.h"
#include "flexrom/core/structural_matrices.h"

namespace fc = flexrom::core;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Resident set now (MB), from /proc/self/statm.
double current_rss_mb() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return -1;
  long pages = 0, resident = 0;
  int got = std::fscanf(f, "%ld %ld", &pages, &resident);
  std::fclose(f);
  return got == 2 ? double(resident) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0) : -1;
}

double peak_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

// CPU seconds used on the whole machine (all processes) so far, from /proc/stat.
double machine_busy_seconds() {
  std::FILE* f = std::fopen("/proc/stat", "r");
  if (!f) return 0;
  unsigned long long v[10] = {0};
  int got = std::fscanf(f, "cpu %llu %llu %llu %llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3],
                        &v[4], &v[5], &v[6], &v[7], &v[8], &v[9]);
  std::fclose(f);
  if (got < 8) return 0;
  unsigned long long busy = v[0] + v[1] + v[2] + v[5] + v[6] + v[7];  // all but idle and iowait
  return double(busy) / double(sysconf(_SC_CLK_TCK));
}

// CPU seconds of this process (all threads).
double own_cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

void write_csc(fc::H5Writer& h5, const std::string& name, const fc::SparseMatrix& A) {
  fc::SparseMatrix C = A;  // compressed copy
  C.makeCompressed();
  const long n = C.cols(), nnz = C.nonZeros();
  std::vector<long> indptr(C.outerIndexPtr(), C.outerIndexPtr() + n + 1);
  std::vector<long> indices(C.innerIndexPtr(), C.innerIndexPtr() + nnz);
  Eigen::VectorXd data = Eigen::Map<const Eigen::VectorXd>(C.valuePtr(), nnz);
  h5.group(name);
  h5.write(name + "/indptr", indptr);
  h5.write(name + "/indices", indices);
  h5.write(name + "/data", data);
  h5.write(name + "/shape", std::vector<long>{C.rows(), C.cols()});
  h5.attribute(name, "storage", std::string("full symmetric, CSC"));
}

std::string json_array(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (long i = 0; i < v.size(); ++i) s += fmt::format("{}{:.17g}", i ? ", " : "", v[i]);
  return s + "]";
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') { o += "\\n"; continue; }
    o += c;
  }
  return o + "\"";
}

// Optional parts of the core's modal API, detected at compile time.
template <class S>
std::string method_name(const S& s) {
  if constexpr (requires { s.method; }) return s.method.empty() ? std::string("?") : std::string(s.method);
  else return "Lanczos (Spectra)";
}
template <class S>
long block_solves(const S& s) {
  if constexpr (requires { s.block_solves; }) return s.block_solves;
  else return 0;
}
template <class S>
double operator_seconds(const S& s) {
  if constexpr (requires { s.operator_seconds; }) return s.operator_seconds;
  else return -1;  // not measured by this core
}
// Seconds of a block-solver phase (multiply_seconds, basis_seconds, check_seconds), -1 when absent.
#define FLEXROM_OPTIONAL_FIELD(name, fallback)                       \
  template <class S>                                                 \
  auto name(const S& s) {                                            \
    if constexpr (requires { s.name; }) return s.name;               \
    else return decltype(fallback)(fallback);                        \
  }
FLEXROM_OPTIONAL_FIELD(multiply_seconds, -1.0)
FLEXROM_OPTIONAL_FIELD(basis_seconds, -1.0)
FLEXROM_OPTIONAL_FIELD(check_seconds, -1.0)
FLEXROM_OPTIONAL_FIELD(block_size, 0L)
FLEXROM_OPTIONAL_FIELD(second_passes, 0L)
FLEXROM_OPTIONAL_FIELD(projected_columns, 0L)
FLEXROM_OPTIONAL_FIELD(subtracted_columns, 0L)
#undef FLEXROM_OPTIONAL_FIELD

// Returns false when the core cannot run the requested method.
template <class O>
bool set_method(O& o, const std::string& m, int block_size) {
  if (m == "default") {
    if constexpr (requires { o.block_size; }) if (block_size) o.block_size = block_size;
    return true;
  }
  if constexpr (requires { typename O::Method; }) {
    if (m == "lanczos") o.method = O::Method::Lanczos;
    else if (m == "block") o.method = O::Method::BlockKrylov;
    else return false;
    if constexpr (requires { o.block_size; }) if (block_size) o.block_size = block_size;
    return true;
  } else {
    return m == "lanczos";  // the only method of this core
  }
}

[[noreturn]] void usage(const char* argv0) {
  fmt::print(stderr, "usage: {} DECK.bdf [--h5 OUT.h5] [--modes N] [--ncv N] [--tol T] "
                     "[--method default|lanczos|block] [--block-size B] [--basis-size M] [--shift S] [--progress] "
                     "[--lower-bound] [--ordering default|amd|metis|nesdis] [--solve-threads N] [--factor-threads N]\n",
             argv0);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::string deck, h5_path;
  std::optional<int> n_modes;
  int ncv = 0, block_size = 0, basis_size = 0, solve_threads = 0, factor_threads = 0;
  bool progress = false, lower_bound = false;
  std::optional<double> tol, shift;
  std::string method = "default", ordering = "default";
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) usage(argv[0]);
      return argv[++i];
    };
    if (a == "--h5") h5_path = next();
    else if (a == "--modes") n_modes = std::stoi(next());
    else if (a == "--ncv") ncv = std::stoi(next());
    else if (a == "--tol") tol = std::stod(next());
    else if (a == "--method") method = next();
    else if (a == "--block-size") block_size = std::stoi(next());
    else if (a == "--basis-size") basis_size = std::stoi(next());
    else if (a == "--shift") shift = std::stod(next());
    else if (a == "--progress") progress = true;
    else if (a == "--lower-bound") lower_bound = true;
    else if (a == "--ordering") ordering = next();
    else if (a == "--solve-threads") solve_threads = std::stoi(next());
    else if (a == "--factor-threads") factor_threads = std::stoi(next());
    else if (a == "-h" || a == "--help") usage(argv[0]);
    else if (!a.empty() && a[0] == '-') usage(argv[0]);
    else if (deck.empty()) deck = a;
    else usage(argv[0]);
  }
  if (deck.empty()) usage(argv[0]);

  try {
    auto t0 = std::chrono::steady_clock::now();
    fc::Model model = fc::read_model(deck);
    double t_read = seconds_since(t0);
    double rss_read = peak_rss_mb();

    t0 = std::chrono::steady_clock::now();
    fc::StructuralMatrices g = fc::assemble(model);
    double t_assemble = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    fc::ConstraintOptions co;
    co.spc_set = fc::case_spc(model);
    fc::ReducedSystem r = fc::apply_constraints(model, g, co);
    double t_constraints = seconds_since(t0);
    double rss_assembled = peak_rss_mb();
    fc::release(g.K);  // the g-set matrices are not needed by the solve
    fc::release(g.M);
    const double rss_before_modes = current_rss_mb();

    fc::ModalOptions mo;  // defaults, except the number of modes (EIGRL ND) and overrides
    const auto& cc = model.case_control;
    std::optional<int> method_sid =
        cc.subcases.empty() ? cc.global.integer("METHOD") : cc.subcases.front().integer("METHOD");
    if (method_sid) {
      auto it = model.eigrls.find(*method_sid);
      if (it != model.eigrls.end() && it->second.nd > 0) mo.n_modes = it->second.nd;
    }
    if (n_modes) mo.n_modes = *n_modes;
    if (ncv) mo.ncv = ncv;
    if (tol) mo.tolerance = *tol;
    if (shift) mo.shift = *shift;
    if constexpr (requires { mo.basis_size; }) if (basis_size) mo.basis_size = basis_size;
    if (progress)
      mo.progress = [t_start = std::chrono::steady_clock::now()](int step, int converged, double worst) {
        fmt::print(stderr, "  step {:3d}: {:4d} converged, worst residual {:.2e} ({:.2f} s)\n", step, converged, worst,
                   seconds_since(t_start));
      };
    using Ordering = fc::FactorizationOptions::Ordering;
    if (ordering == "amd") mo.factorization.ordering = Ordering::AMD;
    else if (ordering == "metis") mo.factorization.ordering = Ordering::METIS;
    else if (ordering == "nesdis") mo.factorization.ordering = Ordering::NESDIS;
    else if (ordering != "default") usage(argv[0]);
    mo.factorization.solve_threads = solve_threads;
    mo.factorization.factor_threads = factor_threads;
    if (!set_method(mo, method, block_size)) {
      fmt::print(stderr, "flexrom_bench_modes: this core has no modal method '{}'\n", method);
      return 3;
    }

    fc::Modes modes;
    double busy0 = machine_busy_seconds(), own0 = own_cpu_seconds();
    t0 = std::chrono::steady_clock::now();
    fc::ModalSummary s = fc::ModalSolver(mo).solve(r.K, r.M, modes);
    double t_modes = seconds_since(t0);
    double own_cpu = own_cpu_seconds() - own0;
    double other_cpu = std::max(0.0, machine_busy_seconds() - busy0 - own_cpu);
    double rss_solved = peak_rss_mb();
    if (!s.converged) fmt::print(stderr, "flexrom_bench_modes: modal solve: {}\n", s.message);

    // Lower bound: the factorization plus the same number of right-hand sides in wide blocks.
    double t_wide = -1, t_refactor = -1;
    long wide_block = 0;
    if (lower_bound && s.converged && s.operator_solves > 0) {
      fc::Factorization f;
      auto t1 = std::chrono::steady_clock::now();
      fc::FactorizationSummary fs = f.factorize(fc::SparseMatrix(r.K - s.shift * r.M), mo.factorization);
      t_refactor = seconds_since(t1);
      if (fs.ok) {
        wide_block = std::min<long>(64, s.operator_solves);
        Eigen::MatrixXd B = Eigen::MatrixXd::Random(r.K.rows(), wide_block), X(r.K.rows(), wide_block);
        t_wide = 0;
        for (long done = 0; done < s.operator_solves; done += wide_block) {
          long c = std::min<long>(wide_block, s.operator_solves - done);
          t1 = std::chrono::steady_clock::now();
          f.solve_inplace(B.data(), X.data(), c);
          t_wide += seconds_since(t1);
        }
      }
    }

    double t_export = 0;
    if (!h5_path.empty()) {
      t0 = std::chrono::steady_clock::now();
      fc::H5Writer h5(h5_path);
      write_csc(h5, "K", r.K);
      write_csc(h5, "M", r.M);
      h5.write("frequencies_hz", modes.frequencies_hz);
      h5.write("eigenvalues", modes.eigenvalues);
      h5.attribute("/", "deck", deck);
      h5.attribute("/", "shift", s.shift);
      h5.commit();
      t_export = seconds_since(t0);
    }

    long ncv_used = mo.ncv ? mo.ncv : std::max<long>(2 * mo.n_modes + 1, mo.n_modes + 20);
    std::string out = "{\n";
    out += fmt::format("  \"peer\": \"flexrom\",\n  \"deck\": {},\n", json_string(deck));
    out += fmt::format("  \"n_aset\": {},\n  \"nnz_K\": {},\n  \"nnz_M\": {},\n", r.K.rows(), r.K.nonZeros(),
                       r.M.nonZeros());
    out += fmt::format("  \"n_modes\": {},\n  \"ncv\": {},\n  \"tolerance\": {:.3g},\n", mo.n_modes, ncv_used,
                       mo.tolerance);
    out += fmt::format("  \"shift\": {:.17g},\n", s.shift);
    out += fmt::format("  \"converged\": {},\n  \"message\": {},\n", s.converged ? "true" : "false",
                       json_string(s.message));
    out += fmt::format("  \"read_seconds\": {:.6f},\n  \"assemble_seconds\": {:.6f},\n", t_read, t_assemble);
    out += fmt::format("  \"constraints_seconds\": {:.6f},\n", t_constraints);
    out += fmt::format("  \"assembly_constraints_seconds\": {:.6f},\n", t_assemble + t_constraints);
    out += fmt::format("  \"modes_seconds\": {:.6f},\n", t_modes);
    out += fmt::format("  \"factor_seconds\": {:.6f},\n  \"solve_seconds\": {:.6f},\n", s.factorization.seconds,
                       s.solve_seconds);
    const fc::FactorizationSummary& fs = s.factorization;
    out += fmt::format("  \"analyze_seconds\": {:.6f},\n", fs.analyze_seconds);
    out += fmt::format("  \"ordering\": {},\n  \"factor_nonzeros\": {},\n  \"factor_gflop\": {:.3f},\n",
                       json_string(fs.ordering), fs.factor_nonzeros, fs.factor_flops * 1e-9);
    out += fmt::format("  \"numeric_factorization\": {},\n", json_string(fs.numeric));
    out += fmt::format("  \"supernodes\": {},\n  \"factor_stored_values\": {},\n", fs.supernodes, fs.stored_values);
    out += fmt::format("  \"method_requested\": {},\n  \"method\": {},\n", json_string(method),
                       json_string(method_name(s)));
    out += fmt::format("  \"iterations\": {},\n  \"operator_solves\": {},\n", s.iterations, s.operator_solves);
    out += fmt::format("  \"block_solves\": {},\n  \"operator_seconds\": {:.6f},\n", block_solves(s),
                       operator_seconds(s));
    out += fmt::format("  \"block_size\": {},\n  \"multiply_seconds\": {:.6f},\n", ::block_size(s),
                       multiply_seconds(s));
    out += fmt::format("  \"second_passes\": {},\n", ::second_passes(s));
    out += fmt::format("  \"projected_columns\": {},\n  \"subtracted_columns\": {},\n", ::projected_columns(s),
                       ::subtracted_columns(s));
    out += fmt::format("  \"basis_seconds\": {:.6f},\n  \"check_seconds\": {:.6f},\n", basis_seconds(s),
                       check_seconds(s));
    out += fmt::format("  \"lower_bound_block\": {},\n  \"lower_bound_solve_seconds\": {:.6f},\n", wide_block,
                       t_wide);
    out += fmt::format("  \"lower_bound_seconds\": {:.6f},\n  \"lower_bound_refactor_seconds\": {:.6f},\n",
                       t_wide >= 0 ? s.factorization.seconds + t_wide : -1.0, t_refactor);
    out += fmt::format("  \"max_residual\": {:.3e},\n  \"max_orthogonality_error\": {:.3e},\n", s.max_residual,
                       s.max_orthogonality_error);
    out += fmt::format("  \"own_cpu_seconds\": {:.2f},\n  \"other_processes_cpu_seconds\": {:.2f},\n", own_cpu,
                       other_cpu);
    out += fmt::format("  \"export_seconds\": {:.6f},\n  \"h5\": {},\n", t_export, json_string(h5_path));
    out += fmt::format("  \"peak_rss_mb_after_read\": {:.1f},\n  \"peak_rss_mb_after_assembly\": {:.1f},\n", rss_read,
                       rss_assembled);
    out += fmt::format("  \"rss_mb_before_modes\": {:.1f},\n", rss_before_modes);
    out += fmt::format("  \"peak_rss_mb_after_modes\": {:.1f},\n  \"peak_rss_mb\": {:.1f},\n", rss_solved,
                       peak_rss_mb());
    out += fmt::format("  \"eigenvalues\": {},\n", json_array(modes.eigenvalues));
    out += fmt::format("  \"frequencies_hz\": {}\n", json_array(modes.frequencies_hz));
    out += "}\n";
    std::fputs(out.c_str(), stdout);
    return s.converged ? 0 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "flexrom_bench_modes: {}\n", e.what());
    return 1;
  }
}
