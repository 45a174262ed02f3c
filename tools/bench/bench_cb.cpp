// flexrom_bench_cb: times the Craig–Bampton reduction of a deck (boundary from its ASET/ASET1)
// and exports the a-set K, M and the boundary indices to HDF5, so that tools/bench/peer_cb.py
// runs the same steps with scipy on the same matrices.
//   flexrom_bench_cb DECK.bdf [--modes N] [--h5 OUT.h5]
// Prints one JSON object: timings of each step, right-hand sides, peak memory, frequencies.
#include <fmt/format.h>
#include <sys/resource.h>

#include <chrono>
#include <string>

#include "flexrom/core/analysis.h"
#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/hdf5_io.h"
#include "flexrom/rom/craig_bampton.h"

namespace fc = flexrom::core;
namespace fr = flexrom::rom;

namespace {

double peak_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) / 1024.0;
}

// Full symmetric CSC, as scipy.sparse.csc_matrix((data, indices, indptr), shape) reads it.
void write_csc(fc::H5Writer& h5, const std::string& name, const fc::SparseMatrix& A) {
  fc::SparseMatrix C = A;
  C.makeCompressed();
  std::vector<long> indptr(C.outerIndexPtr(), C.outerIndexPtr() + C.cols() + 1);
  std::vector<long> indices(C.innerIndexPtr(), C.innerIndexPtr() + C.nonZeros());
  h5.group(name);
  h5.write(name + "/indptr", indptr);
  h5.write(name + "/indices", indices);
  h5.write(name + "/data", Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(C.valuePtr(), C.nonZeros())));
  h5.write(name + "/shape", std::vector<long>{C.rows(), C.cols()});
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: flexrom_bench_cb DECK.bdf [--modes N] [--h5 OUT.h5]\n");
    return 2;
  }
  std::string deck = argv[1], h5_path;
  int n_modes = 50;
  for (int i = 2; i + 1 < argc; i += 2) {
    std::string a = argv[i];
    if (a == "--modes") n_modes = std::stoi(argv[i + 1]);
    if (a == "--h5") h5_path = argv[i + 1];
  }
  try {
    auto t0 = std::chrono::steady_clock::now();
    fc::Model m = fc::read_model(deck);
    fc::StructuralMatrices g = fc::assemble(m);
    fc::ReducedSystem a = fc::apply_constraints(m, g, {});
    double t_model = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double rss_model = peak_mb();
    fr::CraigBamptonOptions o;
    o.boundary = fr::deck_boundary(m);
    o.n_modes = n_modes;
    o.orthogonalize = true;
    fr::CraigBamptonSummary s;
    fr::ReducedModel r = fr::craig_bampton({m, g, a}, o, s);
    if (!s.ok) {
      fmt::print(stderr, "error: {}\n", s.message);
      return 3;
    }
    double rss = peak_mb();
    if (!h5_path.empty()) {
      fc::H5Writer h5(h5_path);
      write_csc(h5, "K", a.K);
      write_csc(h5, "M", a.M);
      std::vector<long> b;
      for (const auto& d : o.boundary) b.push_back(a.aset.index(d));
      h5.write("boundary", b);
      h5.write("fixed_interface_hz", r.fixed_interface_hz);
      h5.write("K_r", r.K);
      h5.write("M_r", r.M);
      h5.commit();
    }
    auto list = [](const Eigen::VectorXd& v) {
      std::string s;
      for (long i = 0; i < v.size(); ++i) s += fmt::format("{}{:.12g}", i ? ", " : "", v[i]);
      return "[" + s + "]";
    };
    fmt::print("{{\n  \"solver\": \"flexrom\",\n  \"dofs\": {},\n  \"boundary\": {},\n  \"modes\": {},\n", a.aset.size(),
               s.n_boundary, s.n_modes);
    fmt::print("  \"model_seconds\": {:.4f},\n  \"factor_seconds\": {:.4f},\n  \"constraint_mode_seconds\": {:.4f},\n",
               t_model, s.factor_seconds, s.constraint_mode_seconds);
    fmt::print("  \"modes_seconds\": {:.4f},\n  \"reduce_seconds\": {:.4f},\n  \"total_seconds\": {:.4f},\n",
               s.modes_seconds, s.reduce_seconds, s.total_seconds);
    fmt::print("  \"operator_solves\": {},\n  \"block_solves\": {},\n", s.operator_solves, s.block_solves);
    fmt::print("  \"peak_mb_model\": {:.1f},\n  \"peak_mb\": {:.1f},\n  \"fixed_interface_hz\": {}\n}}\n", rss_model, rss,
               list(r.fixed_interface_hz));
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  return 0;
}
