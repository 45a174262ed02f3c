// Verification against MSC Nastran (../shared/reference-cases/nastran_beams): one case =
// a SOL 103 deck (ten frequencies, mode shapes at GRID 1..31) and a SOL 101 deck (six tip
// loads). Prints expected and actual side by side and exits non-zero on any failure.
//   flexrom_verify_nastran CASE INPUT_DIR REF_DIR [--freq-tol 1e-3] [--mac-min 0.999] [--disp-tol 1e-3]
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "flexrom/core/analysis.h"
#include "flexrom/core/bdf_reader.h"

using namespace flexrom;

namespace {

std::vector<std::vector<double>> read_csv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open " + path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> r;
    std::stringstream ss(line);
    std::string item;
    while (std::getline(ss, item, ',')) r.push_back(std::stod(item));
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    fmt::print(stderr, "usage: flexrom_verify_nastran CASE INPUT_DIR REF_DIR [--freq-tol T] [--mac-min M] [--disp-tol D]\n");
    return 2;
  }
  std::string name = argv[1], in = argv[2], ref = argv[3];
  double freq_tol = 1e-3, mac_min = 0.999, disp_tol = 1e-3;
  for (int i = 4; i + 1 < argc; i += 2) {
    std::string k = argv[i];
    double v = std::atof(argv[i + 1]);
    if (k == "--freq-tol") freq_tol = v;
    else if (k == "--mac-min") mac_min = v;
    else if (k == "--disp-tol") disp_tol = v;
  }
  int failures = 0;
  try {
    // ---- SOL 103 ----
    core::Model m103 = core::read_model(in + "/" + name + "_sol103.bdf");
    auto fref = read_csv(ref + "/" + name + "/modal_frequencies.csv");
    core::ModalAnalysisOptions mopt;
    mopt.n_modes = int(fref.size()) + 4;  // partners of repeated roots beyond the last one
    core::ModalAnalysis ma = core::run_modes(m103, mopt);
    if (!ma.summary.converged) {
      fmt::print("FAIL modes: {}\n", ma.summary.message);
      return 1;
    }
    fmt::print("{}: SOL 103 (residual max {:.1e}, |PhiT M Phi - I| max {:.1e})\n", name, ma.summary.max_residual,
               ma.summary.max_orthogonality_error);
    fmt::print("  mode   Nastran [Hz]   flexrom [Hz]   error %      MAC\n");
    double worst_f = 0, worst_mac = 1;
    for (size_t k = 0; k < fref.size(); ++k) {
      double fe = fref[k][0];
      if (long(k) >= ma.modes.size()) {
        fmt::print("  {:4d} {:14.6f}   missing\n", k + 1, fe);
        ++failures;
        continue;
      }
      double fa = ma.modes.frequencies_hz[long(k)];
      double err = (fa - fe) / fe;
      // MAC on the reference DOFs (GRID 1..31, six components)
      auto shape = read_csv(ref + "/" + name + fmt::format("/modal_mode{:02d}.csv", k + 1));
      Eigen::VectorXd a(long(shape.size()) * 6), b(long(shape.size()) * 6);
      for (size_t gi = 0; gi < shape.size(); ++gi)
        for (int c = 0; c < 6; ++c) {
          a[long(gi) * 6 + c] = shape[gi][size_t(c)];
          long idx = ma.g.gset.index(int(gi) + 1, c + 1);
          b[long(gi) * 6 + c] = idx >= 0 ? ma.shapes_g(idx, long(k)) : 0.0;
        }
      // Repeated frequencies (symmetric sections) leave the shapes free within their
      // eigenspace: compare with the best vector of that space (subspace MAC).
      std::vector<long> cluster;
      for (long j = 0; j < ma.modes.size(); ++j)
        if (std::abs(ma.modes.frequencies_hz[j] - fa) <= 1e-4 * std::abs(fa)) cluster.push_back(j);
      Eigen::MatrixXd B(a.size(), long(cluster.size()));
      for (size_t j = 0; j < cluster.size(); ++j)
        for (long r = 0; r < a.size(); ++r) {
          long idx = ma.g.gset.index(int(r / 6) + 1, int(r % 6) + 1);
          B(r, long(j)) = idx >= 0 ? ma.shapes_g(idx, cluster[j]) : 0.0;
        }
      Eigen::VectorXd c = B.colPivHouseholderQr().solve(a);
      b = B * c;
      double mac = std::pow(a.dot(b), 2) / (a.squaredNorm() * b.squaredNorm());
      bool ok = std::abs(err) <= freq_tol && mac >= mac_min;
      if (!ok) ++failures;
      worst_f = std::max(worst_f, std::abs(err));
      worst_mac = std::min(worst_mac, mac);
      fmt::print("  {:4d} {:14.6f} {:14.6f} {:+10.5f} {:9.6f} {}\n", k + 1, fe, fa, 100 * err, mac, ok ? "" : "FAIL");
    }
    // ---- SOL 101 ----
    core::Model m101 = core::read_model(in + "/" + name + "_sol101.bdf");
    core::StaticAnalysis sa = core::run_static(m101);
    for (const auto& s : sa.summaries)
      if (!s.ok) {
        fmt::print("FAIL statics: {}\n", s.message);
        return 1;
      }
    const char* labels[6] = {"fx", "fy", "fz", "mx", "my", "mz"};
    double worst_d = 0;
    fmt::print("  SOL 101 tip (GRID 31): component, Nastran, flexrom, error relative to the largest "
               "tip translation/rotation of the case\n");
    for (size_t c = 0; c < sa.cases.size() && c < 6; ++c) {
      auto rows = read_csv(ref + "/" + name + "/static_" + labels[c] + ".csv");
      const auto& tip = rows.back();
      double tmax = 0, rmax = 0;
      for (int k = 0; k < 3; ++k) {
        tmax = std::max(tmax, std::abs(tip[size_t(k)]));
        rmax = std::max(rmax, std::abs(tip[size_t(k) + 3]));
      }
      long base = sa.g.gset.index(int(rows.size()), 1);
      std::string line = fmt::format("  {}:", labels[c]);
      bool ok = true;
      for (int k = 0; k < 6; ++k) {
        double e = tip[size_t(k)], v = sa.cases[c].displacements_g[base + k];
        double scale = k < 3 ? tmax : rmax;
        double err = scale > 0 ? std::abs(v - e) / scale : std::abs(v - e);
        worst_d = std::max(worst_d, err);
        if (err > disp_tol) ok = false;
        line += fmt::format(" [{:+.5e} {:+.5e} {:.1e}]", e, v, err);
      }
      if (!ok) ++failures;
      fmt::print("{}{}\n", line, ok ? "" : " FAIL");
    }
    fmt::print("{}: worst frequency error {:.4f}%, worst MAC {:.6f}, worst tip displacement error {:.4f}% -> {}\n",
               name, 100 * worst_f, worst_mac, 100 * worst_d, failures ? "FAIL" : "PASS");
  } catch (const std::exception& e) {
    fmt::print("FAIL: {}\n", e.what());
    return 1;
  }
  return failures ? 1 : 0;
}
