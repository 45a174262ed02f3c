// Fluent ASCII surface export (surface_data.h), the format the paper's CFD data came in ([GAP]
// §2, §4.2: "element pressure, element area, and the projected areas of elements in three
// directions"). One file per time step.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "flexrom/core/errors.h"
#include "flexrom/rom/surface_data.h"

namespace flexrom::rom {

namespace {

// Fields separated by commas and/or blanks; surrounding quotes dropped.
std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) out.push_back(cur);
    cur.clear();
  };
  for (char ch : line) {
    if (ch == ',' || ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n') {
      flush();
    } else if (ch != '"') {
      cur += char(std::tolower((unsigned char)ch));
    }
  }
  flush();
  return out;
}

}  // namespace

void FluentOptions::validate() const {
  if (area_sign != 1.0 && area_sign != -1.0)
    throw InputError(fmt::format("Fluent reader: area_sign must be +1 or -1 (got {})", area_sign));
}

// The cell force is P_A = −p_A S_A n_A with n_A = area_sign · A/|A| and S_A = |A| (METHODS.md §5);
// with Fluent's default orientation (A out of the fluid, area_sign = −1) this is P_A = p_A A, the
// force Fluent itself reports on a wall.
SurfaceStep read_surface_fluent(const std::string& path, const FluentOptions& options) {
  options.validate();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  const std::vector<std::string> req = {"x-coordinate", "y-coordinate", "z-coordinate", "pressure",
                                        "x-face-area",  "y-face-area",  "z-face-area"};
  std::vector<std::string> names;
  std::vector<int> col;
  int id_col = -1, header_line = 0;
  std::vector<double> vals;
  std::vector<long> ids;
  SurfaceStep s;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    auto t = tokens(line);
    if (t.empty()) continue;
    if (names.empty()) {
      names = t;
      header_line = no;
      for (const auto& r : req) {
        auto it = std::find(names.begin(), names.end(), r);
        if (it == names.end())
          throw InputError(fmt::format(
              "{}:{}: Fluent header has no '{}' column (export x/y/z-coordinate, pressure "
              "and x/y/z-face-area)",
              path, no, r));
        col.push_back(int(it - names.begin()));
      }
      for (const char* idn : {"cellnumber", "nodenumber", "facenumber"}) {
        auto it = std::find(names.begin(), names.end(), idn);
        if (it != names.end()) id_col = int(it - names.begin());
      }
      continue;
    }
    if (t.size() != names.size())
      throw InputError(fmt::format("{}:{}: {} fields, the header (line {}) has {}", path, no,
                                   t.size(), header_line, names.size()));
    for (size_t q = 0; q < req.size(); ++q) {
      const std::string& f = t[size_t(col[q])];
      const char* b = f.data();
      const char* e = f.data() + f.size();
      if (b != e && *b == '+') ++b;
      double v = 0;
      auto [p, ec] = std::from_chars(b, e, v);
      if (ec != std::errc() || p != e || !std::isfinite(v))
        throw InputError(fmt::format("{}:{}: {}: '{}' is not a number", path, no, req[q], f));
      vals.push_back(v);
    }
    if (id_col >= 0) {
      const std::string& f = t[size_t(id_col)];
      long id = 0;
      auto [p, ec] = std::from_chars(f.data(), f.data() + f.size(), id);
      if (ec != std::errc() || p != f.data() + f.size())
        throw InputError(
            fmt::format("{}:{}: {}: '{}' is not an integer", path, no, names[size_t(id_col)], f));
      ids.push_back(id);
    } else {
      ids.push_back(long(s.line.size()) + 1);
    }
    s.line.push_back(no);
  }
  if (names.empty()) throw InputError(path + ": empty file (no Fluent header)");
  const long m = long(s.line.size());
  if (m == 0) throw InputError(fmt::format("{}:{}: header but no data rows", path, header_line));
  auto& g = s.geometry;
  g.centre.resize(m, 3);
  g.normal.resize(m, 3);
  g.area.resize(m);
  s.pressure.resize(m);
  g.id = ids;
  for (long i = 0; i < m; ++i) {
    const double* v = &vals[size_t(i) * 7];
    g.centre.row(i) << v[0], v[1], v[2];
    Eigen::RowVector3d A(v[4], v[5], v[6]);
    double S = A.norm();
    if (!(S > 0))
      throw InputError(fmt::format("{}:{}: cell {}: zero face-area vector", path, s.line[size_t(i)],
                                   ids[size_t(i)]));
    g.area(i) = S;
    g.normal.row(i) = options.area_sign * A / S;
    s.pressure(i) = v[3];
  }
  g.check(path, s.line);
  return s;
}

void write_surface_fluent(const std::string& path, const SurfaceStep& step,
                          const FluentOptions& options) {
  options.validate();
  const auto& g = step.geometry;
  std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw InputError(path + ": cannot create");
  fmt::print(f,
             "cellnumber,    x-coordinate,    y-coordinate,    z-coordinate,        pressure,     "
             "x-face-area,"
             "     y-face-area,     z-face-area\n");
  for (long i = 0; i < g.size(); ++i) {
    Eigen::RowVector3d A = options.area_sign * g.area(i) * g.normal.row(i);
    fmt::print(f, "{:10d}, {: .16E}, {: .16E}, {: .16E}, {: .16E}, {: .16E}, {: .16E}, {: .16E}\n",
               g.id.empty() ? i + 1 : g.id[size_t(i)], g.centre(i, 0), g.centre(i, 1),
               g.centre(i, 2), step.pressure(i), A(0), A(1), A(2));
  }
  bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw InputError(path + ": write failed");
  }
  std::filesystem::rename(tmp, path);
}

std::unique_ptr<SurfaceSeries> open_fluent_series(const std::vector<std::string>& files, double dt,
                                                  double t0, const FluentOptions& options) {
  options.validate();
  return open_step_files(
      files, dt, t0, [options](const std::string& p) { return read_surface_fluent(p, options); },
      "Fluent");
}

}  // namespace flexrom::rom
