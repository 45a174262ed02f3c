// CSV tables of the load transfer (surface_data.h): surface cells per time step, structural nodes,
// nodal forces. Parsed by hand (no CSV library on Debian); every malformed row is reported as
// "file:line: what".
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "flexrom/core/errors.h"
#include "flexrom/rom/surface_data.h"

namespace flexrom::rom {

namespace {

std::string trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string item;
  std::stringstream ss(line);
  while (std::getline(ss, item, ',')) out.push_back(trim(item));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

[[noreturn]] void fail(const std::string& file, int line, const std::string& what) {
  throw InputError(SourceLocation{file, line}.str() + ": " + what);
}

double number(const std::string& s, const std::string& file, int line, const std::string& column) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  double v = 0;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e || s.empty())
    fail(file, line, fmt::format("column '{}': '{}' is not a number", column, s));
  if (!std::isfinite(v)) fail(file, line, fmt::format("column '{}': {} is not finite", column, s));
  return v;
}

long integer(const std::string& s, const std::string& file, int line, const std::string& column) {
  long v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || s.empty())
    fail(file, line, fmt::format("column '{}': '{}' is not an integer", column, s));
  return v;
}

// A CSV table: header names (lower case) and rows with their line numbers.
struct Table {
  std::string file;
  int header_line = 0;
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;
  // Column index of each required name; InputError naming what is missing.
  std::vector<int> columns(const std::vector<std::string>& required) const {
    std::vector<int> idx;
    for (const auto& r : required) {
      auto it = std::find(names.begin(), names.end(), r);
      if (it == names.end()) {
        std::string all;
        for (const auto& q : required) all += (all.empty() ? "" : ",") + q;
        fail(file, header_line, fmt::format("the header has no column '{}' (need {})", r, all));
      }
      idx.push_back(int(it - names.begin()));
    }
    return idx;
  }
  int optional_column(const std::string& name) const {
    auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : int(it - names.begin());
  }
};

Table read_table(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  Table t;
  t.file = path;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    if (t.names.empty()) {
      for (auto& n : split(s)) t.names.push_back(lower(n));
      t.header_line = no;
      continue;
    }
    auto fields = split(s);
    if (fields.size() != t.names.size())
      fail(path, no,
           fmt::format("{} fields, the header (line {}) has {}", fields.size(), t.header_line,
                       t.names.size()));
    t.rows.push_back(std::move(fields));
    t.lines.push_back(no);
  }
  if (t.names.empty()) throw InputError(path + ": empty file (no header row)");
  if (t.rows.empty()) fail(path, t.header_line, "header but no data rows");
  return t;
}

// Writes through "<path>.tmp" and renames, so a failed run leaves no truncated file.
template <class F>
void write_atomically(const std::string& path, F&& body) {
  std::string tmp = path + ".tmp";
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw InputError(path + ": cannot create");
    bool ok = true;
    try {
      body(f);
    } catch (...) {
      std::fclose(f);
      std::remove(tmp.c_str());
      throw;
    }
    ok = std::ferror(f) == 0;
    if (std::fclose(f) != 0 || !ok) {
      std::remove(tmp.c_str());
      throw InputError(path + ": write failed");
    }
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace

SurfaceStep read_surface_csv(const std::string& path) {
  Table t = read_table(path);
  const std::vector<std::string> req = {"x", "y", "z", "nx", "ny", "nz", "area", "pressure"};
  auto c = t.columns(req);
  int cid = t.optional_column("id");
  long m = long(t.rows.size());
  SurfaceStep s;
  s.geometry.centre.resize(m, 3);
  s.geometry.normal.resize(m, 3);
  s.geometry.area.resize(m);
  s.pressure.resize(m);
  s.geometry.id.resize(size_t(m));
  s.line = t.lines;
  for (long i = 0; i < m; ++i) {
    const auto& r = t.rows[size_t(i)];
    int ln = t.lines[size_t(i)];
    double v[8];
    for (int q = 0; q < 8; ++q) v[q] = number(r[size_t(c[size_t(q)])], path, ln, req[size_t(q)]);
    s.geometry.centre.row(i) << v[0], v[1], v[2];
    s.geometry.normal.row(i) << v[3], v[4], v[5];
    s.geometry.area(i) = v[6];
    s.pressure(i) = v[7];
    s.geometry.id[size_t(i)] = cid >= 0 ? integer(r[size_t(cid)], path, ln, "id") : i + 1;
  }
  s.geometry.check(path, s.line);
  return s;
}

void write_surface_csv(const std::string& path, const SurfaceStep& step) {
  const auto& g = step.geometry;
  write_atomically(path, [&](std::FILE* f) {
    fmt::print(f, "id,x,y,z,nx,ny,nz,area,pressure\n");
    for (long i = 0; i < g.size(); ++i)
      fmt::print(f, "{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n",
                 g.id.empty() ? i + 1 : g.id[size_t(i)], g.centre(i, 0), g.centre(i, 1),
                 g.centre(i, 2), g.normal(i, 0), g.normal(i, 1), g.normal(i, 2), g.area(i),
                 step.pressure(i));
  });
}

StructuralNodes read_nodes_csv(const std::string& path) {
  Table t = read_table(path);
  const std::vector<std::string> req = {"id", "x", "y", "z"};
  auto c = t.columns(req);
  StructuralNodes n;
  long m = long(t.rows.size());
  n.xyz.resize(m, 3);
  std::map<long, int> seen;
  for (long i = 0; i < m; ++i) {
    const auto& r = t.rows[size_t(i)];
    int ln = t.lines[size_t(i)];
    long id = integer(r[size_t(c[0])], path, ln, "id");
    auto [it, fresh] = seen.emplace(id, ln);
    if (!fresh)
      fail(path, ln, fmt::format("node {} is already defined on line {}", id, it->second));
    n.id.push_back(id);
    for (int q = 0; q < 3; ++q)
      n.xyz(i, q) = number(r[size_t(c[size_t(q + 1)])], path, ln, req[size_t(q + 1)]);
  }
  return n;
}

void write_nodes_csv(const std::string& path, const StructuralNodes& nodes) {
  write_atomically(path, [&](std::FILE* f) {
    fmt::print(f, "id,x,y,z\n");
    for (long i = 0; i < nodes.size(); ++i)
      fmt::print(f, "{},{:.17g},{:.17g},{:.17g}\n", nodes.id[size_t(i)], nodes.xyz(i, 0),
                 nodes.xyz(i, 1), nodes.xyz(i, 2));
  });
}

void write_forces_csv(const std::string& path, const std::vector<long>& id,
                      const MatrixX3& forces) {
  if (long(id.size()) != forces.rows())
    throw std::invalid_argument("write_forces_csv: ids and forces differ in length");
  write_atomically(path, [&](std::FILE* f) {
    fmt::print(f, "id,fx,fy,fz\n");
    for (long i = 0; i < forces.rows(); ++i)
      fmt::print(f, "{},{:.17g},{:.17g},{:.17g}\n", id[size_t(i)], forces(i, 0), forces(i, 1),
                 forces(i, 2));
  });
}

}  // namespace flexrom::rom
