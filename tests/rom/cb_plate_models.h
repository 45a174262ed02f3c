#pragma once
// A simply supported plate and its two halves, as Nastran users build them: CQUAD4 + PSHELL,
// every grid PS=126 (plate bending only: w, θx, θy free), SPC1 3 on the outer edges, and each
// half's ASET1 on the shared line x = a/2: components 345 at its inner grids, 45 at its two ends
// (where w is on the supported edge). Used by the assembly tests (issue 14 items 3 and 4).
#include <fmt/format.h>

#include <string>

namespace flexrom::test {

struct PlateMesh {
  int nx = 8, ny = 4;       // elements of the whole plate (nx even)
  double a = 0.8, b = 0.4;  // m
  int gid(int i, int j) const { return 1 + i + (nx + 1) * j; }
};

// Columns i0..i1 of the mesh; `aset_column` >= 0 puts the ASET1 cards on that column.
inline std::string plate_deck(const PlateMesh& p, int i0, int i1, int aset_column = -1) {
  std::string s = "PARAM,COUPMASS,1\nMAT1,1,7.0E10,,0.3,2700.\nPSHELL,1,1,0.002,1,,1\n";
  for (int j = 0; j <= p.ny; ++j)
    for (int i = i0; i <= i1; ++i)
      s += fmt::format("GRID,{},,{:.6f},{:.6f},0.,,126\n", p.gid(i, j), p.a * i / p.nx, p.b * j / p.ny);
  for (int j = 0; j < p.ny; ++j)
    for (int i = i0; i < i1; ++i)
      s += fmt::format("CQUAD4,{},1,{},{},{},{}\n", p.gid(i, j), p.gid(i, j), p.gid(i + 1, j), p.gid(i + 1, j + 1),
                       p.gid(i, j + 1));
  for (int j = 0; j <= p.ny; ++j)
    for (int i = i0; i <= i1; ++i)
      if (i == 0 || i == p.nx || j == 0 || j == p.ny) s += fmt::format("SPC1,1,3,{}\n", p.gid(i, j));
  if (aset_column >= 0) {
    s += "ASET1,345";
    for (int j = 1; j < p.ny; ++j) s += fmt::format(",{}", p.gid(aset_column, j));
    s += fmt::format("\nASET1,45,{},{}\n", p.gid(aset_column, 0), p.gid(aset_column, p.ny));
  }
  return s;
}

}  // namespace flexrom::test
