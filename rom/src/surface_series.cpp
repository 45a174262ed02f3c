// Surface data shared by the readers (surface_data.h): geometry checks, a series of one file per
// time step read on demand, and the expansion of a step-file pattern.
#include <fmt/format.h>
#include <glob.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "flexrom/core/errors.h"
#include "flexrom/rom/surface_data.h"

namespace flexrom::rom {

void SurfaceGeometry::check(const std::string& source, const std::vector<int>& lines) {
  const long m = size();
  if (centre.rows() != m || normal.rows() != m)
    throw InputError(fmt::format("{}: {} centres, {} normals, {} areas", source, centre.rows(),
                                 normal.rows(), m));
  if (m == 0) throw InputError(source + ": no surface cells");
  if (id.empty())
    for (long i = 0; i < m; ++i) id.push_back(i + 1);
  auto where = [&](long i) {
    if (size_t(i) < lines.size())
      return fmt::format("{}:{}: cell {}", source, lines[size_t(i)], id[size_t(i)]);
    return fmt::format("{}: cell {}", source, id[size_t(i)]);
  };
  for (long i = 0; i < m; ++i) {
    if (!centre.row(i).allFinite() || !normal.row(i).allFinite() || !std::isfinite(area(i)))
      throw InputError(where(i) + ": coordinates, normal or area not finite");
    if (area(i) < 0) throw InputError(where(i) + fmt::format(": negative area {}", area(i)));
    double len = normal.row(i).norm();
    if (std::abs(len - 1.0) > 1e-3)
      throw InputError(where(i) +
                       fmt::format(": normal ({}, {}, {}) is not a unit vector (|n| = {:.6g})",
                                   normal(i, 0), normal(i, 1), normal(i, 2), len));
    normal.row(i) /= len;
  }
}

namespace {

class StepFileSeries : public SurfaceSeries {
 public:
  StepFileSeries(std::vector<std::string> files, double dt, double t0,
                 std::function<SurfaceStep(const std::string&)> reader, std::string format)
      : files_(std::move(files)), reader_(std::move(reader)), format_(std::move(format)) {
    if (files_.empty()) throw InputError(format_ + " surface series: no step files");
    if (!(std::isfinite(dt) && dt > 0))
      throw InputError(fmt::format("{} surface series: time step {} must be > 0", format_, dt));
    SurfaceStep first = reader_(files_[0]);
    geometry_ = std::move(first.geometry);
    first_pressure_ = std::move(first.pressure);
    times_.resize(long(files_.size()));
    for (long i = 0; i < times_.size(); ++i) times_(i) = t0 + double(i) * dt;
    scale_ = std::max(1.0, geometry_.centre.cwiseAbs().maxCoeff());
  }
  const SurfaceGeometry& geometry() const override { return geometry_; }
  long steps() const override { return long(files_.size()); }
  const Eigen::VectorXd& times() const override { return times_; }
  std::string describe() const override {
    return fmt::format("{} step files {} … ({} steps)", format_, files_.front(), files_.size());
  }
  void read(long first, long count, Eigen::MatrixXd& p) override {
    if (first < 0 || count < 0 || first + count > steps())
      throw std::out_of_range("StepFileSeries::read");
    p.resize(geometry_.size(), count);
    for (long s = 0; s < count; ++s) {
      long k = first + s;
      if (k == 0) {
        p.col(s) = first_pressure_;
        continue;
      }
      SurfaceStep st = reader_(files_[size_t(k)]);
      compare(st, files_[size_t(k)]);
      p.col(s) = st.pressure;
    }
  }

 private:
  // Every step repeats the geometry of the first (1e-9 relative): the transfer matrix is built
  // once.
  void compare(const SurfaceStep& st, const std::string& file) const {
    const auto& g = st.geometry;
    if (g.size() != geometry_.size())
      throw InputError(fmt::format("{}: {} cells, the first step ({}) has {}", file, g.size(),
                                   files_[0], geometry_.size()));
    for (long i = 0; i < g.size(); ++i) {
      double dc = (g.centre.row(i) - geometry_.centre.row(i)).cwiseAbs().maxCoeff() / scale_;
      double dn = (g.normal.row(i) - geometry_.normal.row(i)).cwiseAbs().maxCoeff();
      double da =
          std::abs(g.area(i) - geometry_.area(i)) / std::max(geometry_.area.maxCoeff(), 1e-300);
      if (dc > 1e-9 || dn > 1e-9 || da > 1e-9) {
        std::string where =
            size_t(i) < st.line.size() ? fmt::format("{}:{}", file, st.line[size_t(i)]) : file;
        throw InputError(fmt::format(
            "{}: cell {}: geometry differs from the first step ({}); the surface must not "
            "move between steps",
            where, g.id.empty() ? i + 1 : g.id[size_t(i)], files_[0]));
      }
    }
  }
  std::vector<std::string> files_;
  std::function<SurfaceStep(const std::string&)> reader_;
  std::string format_;
  SurfaceGeometry geometry_;
  Eigen::VectorXd first_pressure_, times_;
  double scale_ = 1;
};

// Natural order: digit runs compare by value, so step_2 sorts before step_10.
bool natural_less(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit((unsigned char)a[i]) && std::isdigit((unsigned char)b[j])) {
      size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit((unsigned char)a[i2])) ++i2;
      while (j2 < b.size() && std::isdigit((unsigned char)b[j2])) ++j2;
      std::string da = a.substr(i, i2 - i), db = b.substr(j, j2 - j);
      da.erase(0, std::min(da.find_first_not_of('0'), da.size()));
      db.erase(0, std::min(db.find_first_not_of('0'), db.size()));
      if (da.size() != db.size()) return da.size() < db.size();
      if (da != db) return da < db;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

}  // namespace

std::unique_ptr<SurfaceSeries> open_step_files(
    const std::vector<std::string>& files, double dt, double t0,
    std::function<SurfaceStep(const std::string&)> reader, const std::string& format) {
  return std::make_unique<StepFileSeries>(files, dt, t0, std::move(reader), format);
}

std::unique_ptr<SurfaceSeries> open_csv_series(const std::vector<std::string>& files, double dt,
                                               double t0) {
  return open_step_files(files, dt, t0, read_surface_csv, "CSV");
}

std::vector<std::string> expand_step_files(const std::string& pattern) {
  glob_t g{};
  int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<std::string> files;
  if (rc == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i) files.emplace_back(g.gl_pathv[i]);
  globfree(&g);
  if (files.empty()) throw InputError("no step files match '" + pattern + "'");
  std::sort(files.begin(), files.end(), natural_less);
  return files;
}

}  // namespace flexrom::rom
