// Bulk data cards -> core::Model. Card formats follow the MSC Nastran Quick Reference Guide.
#include "flexrom/core/bdf_reader.h"

#include <fmt/format.h>

#include <functional>
#include <stdexcept>

#include "flexrom/core/beam_sections.h"
#include "flexrom/core/bdf_fields.h"
#include "flexrom/core/element_quality.h"
#include "bdf_reader_shells_solids.h"
#include "bdf_reader_dynamics.h"

namespace flexrom::core {

double Model::param_real(const std::string& name, double fallback) const {
  auto it = params.find(name);
  if (it == params.end()) return fallback;
  auto v = parse_nastran_real(it->second);
  return v ? *v : fallback;
}

int Model::param_int(const std::string& name, int fallback) const {
  auto it = params.find(name);
  if (it == params.end()) return fallback;
  auto v = parse_nastran_int(it->second);
  return v ? static_cast<int>(*v) : fallback;
}

std::string Model::param_str(const std::string& name, const std::string& fallback) const {
  auto it = params.find(name);
  return it == params.end() ? fallback : it->second;
}

int Model::barmass() const {
  auto it = executive.nastran.find("BARMASS");
  if (it == executive.nastran.end()) return 0;
  auto v = parse_nastran_int(it->second);
  return v ? static_cast<int>(*v) : 0;
}

const Grid& Model::grid(int id, const SourceLocation& where, const std::string& card,
                        long card_id) const {
  auto it = grids.find(id);
  if (it == grids.end()) throw InputError(where, card, card_id, fmt::format("GRID {} is not defined", id));
  return it->second;
}

namespace {

// Cards that have no effect on what flexrom computes (output, plotting, optimisation,
// other solution sequences' data); counted, not read.
const std::set<std::string> kNoEffect = {
    "PLOTEL", "DTI",    "DOPTPRM", "DESVAR", "DRESP1", "DRESP2", "DCONSTR", "DCONADD", "DVPREL1",
    "DVPREL2", "DLINK", "TABDMP1", "FREQ",   "FREQ1",  "FREQ2",   "NLPARM",  "MAT4",
    "MAT5",   "TEMPD",  "MONPNT1", "SPOINT", "BCTSET", "BSURF",  "GRDSET_IGNORED"};

// Physics cards that flexrom does not (yet) support: reading on would give wrong answers.
// Any card that is neither read, nor listed in kNoEffect, is rejected the same way.

struct Builder {
  Model& m;
  std::vector<std::pair<int, const BulkCard*>> pending_cord2, pending_cord1;

  template <class Map>
  void insert_unique(Map& map, int id, typename Map::mapped_type value, const CardFields& f) {
    auto [it, fresh] = map.emplace(id, std::move(value));
    if (!fresh)
      f.fail(fmt::format("duplicate id {} (first defined at {})", id, it->second.where.str()));
  }

  int positive_id(const CardFields& f, size_t i, const char* label) {
    long v = f.integer(i, label);
    if (v <= 0) f.fail(i, fmt::format("{} must be a positive integer, got {}", label, v));
    return static_cast<int>(v);
  }

  Vec3 vec3(const CardFields& f, size_t i, const char* a, const char* b, const char* c,
            double fallback = 0) {
    return {f.real_or(i, a, fallback), f.real_or(i + 1, b, fallback), f.real_or(i + 2, c, fallback)};
  }

  // Integer list of a SPC1/SET1/RBE2-style card from field `first`, with "THRU".
  std::vector<int> id_list(const CardFields& f, size_t first, const char* label) {
    std::vector<int> ids;
    for (size_t i = first; i < f.size(); ++i) {
      if (f.blank(i)) continue;
      if (f.raw(i) == "THRU") {
        if (ids.empty() || i + 1 >= f.size()) f.fail(i, std::string(label) + ": THRU without a range");
        int a = ids.back(), b = static_cast<int>(f.integer(i + 1, label));
        if (b < a) f.fail(i, fmt::format("{}: THRU range {} to {} is decreasing", label, a, b));
        for (int k = a + 1; k <= b; ++k) ids.push_back(k);
        ++i;
        continue;
      }
      ids.push_back(static_cast<int>(f.integer(i, label)));
    }
    return ids;
  }

  void grid(const CardFields& f) {
    Grid g;
    g.id = positive_id(f, 1, "ID");
    g.cp = static_cast<int>(f.integer_or(2, "CP", 0));
    g.x_input = vec3(f, 3, "X1", "X2", "X3");
    g.cd = static_cast<int>(f.integer_or(6, "CD", 0));
    g.ps = parse_components(f, 7, "PS", true);
    if (!f.blank(8) && f.integer(8, "SEID") != 0) f.fail(8, "superelements (SEID) are not supported");
    g.where = f.card().where;
    insert_unique(m.grids, g.id, g, f);
  }

  // CORD2R/C/S are resolved later (they may reference each other); the type comes from the name.
  void cord2(const CardFields& f) {
    int id = positive_id(f, 1, "CID");
    if (m.coords.count(id)) f.fail(fmt::format("duplicate coordinate system {}", id));
    for (const auto& [other, card] : pending_cord2)
      if (other == id) f.fail(fmt::format("duplicate coordinate system {} (first defined at {})", id, card->where.str()));
    pending_cord2.emplace_back(id, &f.card());
  }

  void cord1r(const CardFields& f) {
    // CORD1R may define two systems per card.
    for (size_t base : {size_t(1), size_t(5)}) {
      if (f.blank(base)) continue;
      pending_cord1.emplace_back(positive_id(f, base, "CID"), &f.card());
    }
  }

  void mat1(const CardFields& f) {
    Material mt;
    mt.id = positive_id(f, 1, "MID");
    bool hasE = !f.blank(2), hasG = !f.blank(3), hasNu = !f.blank(4);
    double E = f.real_or(2, "E", 0), G = f.real_or(3, "G", 0), nu = f.real_or(4, "NU", 0);
    if (!hasE && !hasG) f.fail(2, "E and G are both blank");
    // Nastran's rules for the missing one of E, G, NU.
    if (hasE && hasG && !hasNu) nu = E / (2 * G) - 1;
    else if (hasE && !hasG) G = hasNu ? E / (2 * (1 + nu)) : 0.0;
    else if (!hasE && hasG) E = hasNu ? 2 * (1 + nu) * G : 0.0;
    if (E < 0 || G < 0) f.fail(2, "E and G must not be negative");
    if (hasNu && !(nu > -1 && nu <= 0.5)) f.fail(4, fmt::format("NU = {} is outside (-1, 0.5]", nu));
    if (hasE && hasG && !hasNu && !(G > 0)) f.fail(3, "G = 0 with E given: NU = E/2G - 1 is undefined");
    mt.E = E;
    mt.G = G;
    mt.nu = nu;
    mt.rho = f.real_or(5, "RHO", 0);
    mt.where = f.card().where;
    insert_unique(m.materials, mt.id, mt, f);
  }

  void pbar(const CardFields& f) {
    BeamProperty p;
    p.kind = BeamProperty::Kind::PBAR;
    p.id = positive_id(f, 1, "PID");
    p.mid = positive_id(f, 2, "MID");
    BeamSection s;
    s.A = f.real_or(3, "A", 0);
    s.I1 = f.real_or(4, "I1", 0);
    s.I2 = f.real_or(5, "I2", 0);
    s.J = f.real_or(6, "J", 0);
    s.nsm = f.real_or(7, "NSM", 0);
    // continuation 1: stress recovery points C1..F2 (no effect here); continuation 2: K1 K2 I12
    p.k1 = f.real_or(17, "K1", 0);
    p.k2 = f.real_or(18, "K2", 0);
    s.I12 = f.real_or(19, "I12", 0);
    if (s.A < 0 || s.I1 < 0 || s.I2 < 0 || s.J < 0) f.fail(3, "A, I1, I2 and J must not be negative");
    if (s.I1 * s.I2 < s.I12 * s.I12) f.fail(19, "I1*I2 must exceed I12^2");
    p.end_a = p.end_b = s;
    p.stations = {{0.0, s}, {1.0, s}};
    p.where = f.card().where;
    insert_unique(m.beam_props, p.id, p, f);
  }

  // Shared by PBARL and PBEAML: GROUP and TYPE; returns the shape's number of dimensions.
  int section_header(const CardFields& f, BeamProperty& p) {
    std::string group = f.string_or(3, "GROUP", "MSCBML0");
    if (group != "MSCBML0") f.fail(3, "only the MSCBML0 section library is supported, got '" + group + "'");
    p.section_type = f.string_or(4, "TYPE", "");
    try {
      return section_dimension_count(p.section_type);
    } catch (const std::invalid_argument& e) {
      f.fail(4, e.what());
    }
  }

  // Shared by PBARL and PBEAML: reads `n` dimensions from flat field i.
  std::vector<double> dims_at(const CardFields& f, size_t i, int n) {
    std::vector<double> d;
    for (int k = 0; k < n; ++k) d.push_back(f.real(i + k, ("DIM" + std::to_string(k + 1)).c_str()));
    return d;
  }

  void pbarl(const CardFields& f) {
    BeamProperty p;
    p.kind = BeamProperty::Kind::PBARL;
    p.id = positive_id(f, 1, "PID");
    p.mid = positive_id(f, 2, "MID");
    int n = section_header(f, p);
    auto d = dims_at(f, 9, n);
    BeamSection s;
    s.nsm = f.real_or(9 + n, "NSM", 0);
    p.dims = {{0.0, d}};
    p.end_a = p.end_b = s;  // A, I, J filled in once the material (ν) is known
    p.stations = {{0.0, s}, {1.0, s}};
    p.where = f.card().where;
    insert_unique(m.beam_props, p.id, p, f);
  }

  void pbeam(const CardFields& f) {
    BeamProperty p;
    p.kind = BeamProperty::Kind::PBEAM;
    p.id = positive_id(f, 1, "PID");
    p.mid = positive_id(f, 2, "MID");
    BeamSection a;
    a.A = f.real_or(3, "A(A)", 0);
    a.I1 = f.real_or(4, "I1(A)", 0);
    a.I2 = f.real_or(5, "I2(A)", 0);
    a.I12 = f.real_or(6, "I12(A)", 0);
    a.J = f.real_or(7, "J(A)", 0);
    a.nsm = f.real_or(8, "NSM(A)", 0);
    // Continuation 1: C1..F2 (A). Then station lines: SO, X/XB, A, I1, I2, I12, J, NSM, each
    // optionally followed by a stress-point line when SO is YES; the last station line is
    // followed by the K1/K2 line and the M/N offsets line. The station lines are recognised by
    // their SO field (YES, YESA, NO); the first line that is not one is the K1 line.
    std::vector<std::pair<double, BeamSection>> st = {{0.0, a}};
    auto at = [](size_t l, int k) { return 1 + 8 * l + static_cast<size_t>(k); };
    auto is_so = [&](size_t l) {
      const std::string& so = f.raw(at(l, 0));
      return so == "YES" || so == "YESA" || so == "NO";
    };
    // physical line 1 holds the stress points at end A unless it already is a station line
    size_t line = is_so(1) ? 1 : 2;
    while (true) {
      if (!is_so(line)) break;
      std::string so = f.raw(at(line, 0));
      BeamSection s = a;
      double x = f.real(at(line, 1), "X/XB");
      if (so == "YESA") {
        s = st.back().second;  // values as at end A
      }
      s.A = f.real_or(at(line, 2), "A", st.back().second.A);
      s.I1 = f.real_or(at(line, 3), "I1", st.back().second.I1);
      s.I2 = f.real_or(at(line, 4), "I2", st.back().second.I2);
      s.I12 = f.real_or(at(line, 5), "I12", st.back().second.I12);
      s.J = f.real_or(at(line, 6), "J", st.back().second.J);
      s.nsm = f.real_or(at(line, 7), "NSM", st.back().second.nsm);
      if (!(x > st.back().first)) f.fail(at(line, 1), "X/XB must increase along the beam");
      if (x > 1.0) f.fail(at(line, 1), "X/XB must not exceed 1.0");
      st.emplace_back(x, s);
      line += 1;
      if (so == "YES") line += 1;  // its stress-point line (C1..F2) follows
    }
    if (st.back().first != 1.0) {
      // End B not given: same as the last station given.
      st.emplace_back(1.0, st.back().second);
    }
    p.k1 = f.real_or(at(line, 0), "K1", 1.0);
    p.k2 = f.real_or(at(line, 1), "K2", 1.0);
    double s1 = f.real_or(at(line, 2), "S1", 0), s2 = f.real_or(at(line, 3), "S2", 0);
    (void)s1;
    (void)s2;
    double nsia = f.real_or(at(line, 4), "NSI(A)", 0);
    double nsib = f.real_or(at(line, 5), "NSI(B)", nsia);
    double cwa = f.real_or(at(line, 6), "CW(A)", 0);
    double cwb = f.real_or(at(line, 7), "CW(B)", cwa);
    size_t ol = line + 1;
    double m1a = f.real_or(at(ol, 0), "M1(A)", 0), m2a = f.real_or(at(ol, 1), "M2(A)", 0);
    double m1b = f.real_or(at(ol, 2), "M1(B)", m1a), m2b = f.real_or(at(ol, 3), "M2(B)", m2a);
    double n1a = f.real_or(at(ol, 4), "N1(A)", 0), n2a = f.real_or(at(ol, 5), "N2(A)", 0);
    double n1b = f.real_or(at(ol, 6), "N1(B)", n1a), n2b = f.real_or(at(ol, 7), "N2(B)", n2a);
    for (auto& [x, s] : st) {
      s.nsi = nsia + x * (nsib - nsia);
      s.cw = cwa + x * (cwb - cwa);
      s.m1 = m1a + x * (m1b - m1a);
      s.m2 = m2a + x * (m2b - m2a);
      s.n1 = n1a + x * (n1b - n1a);
      s.n2 = n2a + x * (n2b - n2a);
      if (s.A <= 0) f.fail(3, fmt::format("A must be > 0 at X/XB = {}", x));
    }
    p.stations = st;
    p.end_a = st.front().second;
    p.end_b = st.back().second;
    p.where = f.card().where;
    insert_unique(m.beam_props, p.id, p, f);
  }

  void pbeaml(const CardFields& f) {
    BeamProperty p;
    p.kind = BeamProperty::Kind::PBEAML;
    p.id = positive_id(f, 1, "PID");
    p.mid = positive_id(f, 2, "MID");
    int n = section_header(f, p);
    // From flat field 9: DIM1..DIMn(A), NSM(A), then repeated: SO, X/XB, DIM1..DIMn, NSM.
    size_t i = 9;
    std::vector<std::pair<double, BeamSection>> st;
    BeamSection s;
    auto d = dims_at(f, i, n);
    s.nsm = f.real_or(i + n, "NSM(A)", 0);
    p.dims.emplace_back(0.0, d);
    st.emplace_back(0.0, s);
    i += n + 1;
    while (i < f.size() && !f.blank(i)) {
      std::string so = f.raw(i);
      if (so != "YES" && so != "NO") f.fail(i, "SO must be YES or NO, got '" + so + "'");
      double x = f.real(i + 1, "X/XB");
      if (!(x > st.back().first) || x > 1.0) f.fail(i + 1, "X/XB must increase and not exceed 1.0");
      std::vector<double> dd;
      for (int k = 0; k < n; ++k)
        dd.push_back(f.real_or(i + 2 + k, ("DIM" + std::to_string(k + 1)).c_str(), p.dims.back().second[k]));
      BeamSection sk;
      sk.nsm = f.real_or(i + 2 + n, "NSM", st.back().second.nsm);
      p.dims.emplace_back(x, dd);
      st.emplace_back(x, sk);
      i += n + 3;
    }
    if (st.back().first != 1.0) {
      p.dims.emplace_back(1.0, p.dims.back().second);
      st.emplace_back(1.0, st.back().second);
    }
    p.stations = st;
    p.where = f.card().where;
    insert_unique(m.beam_props, p.id, p, f);
  }

  void orientation(const CardFields& f, size_t i, std::optional<Vec3>& v, int& g0) {
    if (f.is_integer(i) && f.blank(i + 1) && f.blank(i + 2)) {
      g0 = static_cast<int>(f.integer(i, "G0"));
      if (g0 <= 0) f.fail(i, "G0 must be a positive grid id");
    } else if (!f.blank(i) || !f.blank(i + 1) || !f.blank(i + 2)) {
      v = vec3(f, i, "X1", "X2", "X3");
    }
  }

  void cbar(const CardFields& f, bool beam) {
    BeamElementCard e;
    e.cbeam = beam;
    e.id = positive_id(f, 1, "EID");
    e.pid = static_cast<int>(f.integer_or(2, "PID", e.id));
    e.ga = positive_id(f, 3, "GA");
    e.gb = positive_id(f, 4, "GB");
    if (e.ga == e.gb) f.fail(4, "GA and GB are the same grid");
    orientation(f, 5, e.v, e.g0);
    if (!e.v && e.g0 == 0) f.fail(5, "orientation vector (X1, X2, X3) or G0 is required");
    if (beam) {
      if (!f.blank(8) && !f.is_real(8)) e.offt = f.raw(8);  // OFFT (BIT is a real)
    } else {
      e.offt = f.string_or(8, "OFFT", "GGG");
    }
    if (e.offt.size() != 3) f.fail(8, "OFFT must be three letters (e.g. GGG)");
    e.pa = parse_components(f, 9, "PA", true);
    e.pb = parse_components(f, 10, "PB", true);
    e.wa = vec3(f, 11, "W1A", "W2A", "W3A");
    e.wb = vec3(f, 14, "W1B", "W2B", "W3B");
    if (beam && (!f.blank(17) || !f.blank(18))) f.fail(17, "warping DOFs (SA, SB) are not supported");
    e.where = f.card().where;
    insert_unique(m.beams, e.id, e, f);
  }

  void prod(const CardFields& f) {
    RodProperty p;
    p.id = positive_id(f, 1, "PID");
    p.mid = positive_id(f, 2, "MID");
    p.A = f.real(3, "A");
    p.J = f.real_or(4, "J", 0);
    p.C = f.real_or(5, "C", 0);
    p.nsm = f.real_or(6, "NSM", 0);
    p.where = f.card().where;
    insert_unique(m.rod_props, p.id, p, f);
  }

  void crod(const CardFields& f) {
    RodElement e;
    e.id = positive_id(f, 1, "EID");
    e.pid = static_cast<int>(f.integer_or(2, "PID", e.id));
    e.ga = positive_id(f, 3, "G1");
    e.gb = positive_id(f, 4, "G2");
    e.where = f.card().where;
    insert_unique(m.rods, e.id, e, f);
  }

  void conrod(const CardFields& f) {
    RodElement e;
    e.conrod = true;
    e.id = positive_id(f, 1, "EID");
    e.ga = positive_id(f, 2, "G1");
    e.gb = positive_id(f, 3, "G2");
    e.own.mid = positive_id(f, 4, "MID");
    e.own.A = f.real(5, "A");
    e.own.J = f.real_or(6, "J", 0);
    e.own.C = f.real_or(7, "C", 0);
    e.own.nsm = f.real_or(8, "NSM", 0);
    e.own.where = e.where = f.card().where;
    insert_unique(m.rods, e.id, e, f);
  }

  void pelas(const CardFields& f) {
    for (size_t base : {size_t(1), size_t(5)}) {
      if (f.blank(base)) continue;
      SpringProperty p;
      p.id = positive_id(f, base, "PID");
      p.k = f.real(base + 1, "K");
      p.ge = f.real_or(base + 2, "GE", 0);
      p.s = f.real_or(base + 3, "S", 0);
      p.where = f.card().where;
      insert_unique(m.spring_props, p.id, p, f);
    }
  }

  int component(const CardFields& f, size_t i, const char* label, bool required) {
    if (f.blank(i)) {
      if (required) f.fail(i, std::string(label) + " is required");
      return 0;
    }
    long c = f.integer(i, label);
    if (c < 0 || c > 6) f.fail(i, fmt::format("{} must be a component 0-6, got {}", label, c));
    return static_cast<int>(c);
  }

  void celas(const CardFields& f, bool own_k) {
    SpringElement e;
    e.id = positive_id(f, 1, "EID");
    if (own_k) {
      e.k = f.real(2, "K");
      e.has_own_k = true;
    } else {
      e.pid = static_cast<int>(f.integer_or(2, "PID", e.id));
    }
    e.g1 = static_cast<int>(f.integer_or(3, "G1", 0));
    e.c1 = component(f, 4, "C1", false);
    e.g2 = static_cast<int>(f.integer_or(5, "G2", 0));
    e.c2 = component(f, 6, "C2", false);
    if (e.g1 == 0 && e.g2 == 0) f.fail(3, "G1 and G2 are both blank");
    if ((e.g1 && e.c1 == 0) || (e.g2 && e.c2 == 0)) f.fail(4, "a grid needs a component 1-6");
    e.where = f.card().where;
    insert_unique(m.springs, e.id, e, f);
  }

  void pbush(const CardFields& f) {
    BushProperty p;
    p.id = positive_id(f, 1, "PID");
    // Lines keyed by "K", "B", "GE", "RCV", "M" in field 2 of each line (line 1 field 3).
    for (size_t line = 0; line * 8 + 2 < f.size(); ++line) {
      size_t k0 = line * 8 + 2;
      std::string key = f.raw(k0);
      double* dst = key == "K" ? p.k : key == "B" ? p.b : key == "GE" ? p.ge : key == "M" ? p.m : nullptr;
      if (key == "RCV" || key.empty()) continue;
      if (!dst) f.fail(k0, "PBUSH line '" + key + "' is not supported");
      int count = key == "GE" ? 6 : 6;
      for (int c = 0; c < count; ++c) dst[c] = f.real_or(k0 + 1 + c, (key + std::to_string(c + 1)).c_str(), 0);
    }
    p.where = f.card().where;
    insert_unique(m.bush_props, p.id, p, f);
  }

  void cbush(const CardFields& f) {
    BushElement e;
    e.id = positive_id(f, 1, "EID");
    e.pid = static_cast<int>(f.integer_or(2, "PID", e.id));
    e.ga = positive_id(f, 3, "GA");
    e.gb = static_cast<int>(f.integer_or(4, "GB", 0));
    orientation(f, 5, e.v, e.g0);
    if (!f.blank(8)) e.cid = static_cast<int>(f.integer(8, "CID"));
    e.s = f.real_or(9, "S", 0.5);
    e.ocid = static_cast<int>(f.integer_or(10, "OCID", -1));
    e.s_offset = vec3(f, 11, "S1", "S2", "S3");
    e.where = f.card().where;
    insert_unique(m.bushes, e.id, e, f);
  }

  void conm2(const CardFields& f) {
    ConcentratedMass c;
    c.id = positive_id(f, 1, "EID");
    c.g = positive_id(f, 2, "G");
    c.cid = static_cast<int>(f.integer_or(3, "CID", 0));
    c.mass = f.real_or(4, "M", 0);
    c.offset = vec3(f, 5, "X1", "X2", "X3");
    double i11 = f.real_or(9, "I11", 0), i21 = f.real_or(10, "I21", 0), i22 = f.real_or(11, "I22", 0);
    double i31 = f.real_or(12, "I31", 0), i32 = f.real_or(13, "I32", 0), i33 = f.real_or(14, "I33", 0);
    // Nastran's CONM2 inertia: I21, I31, I32 are the negated products (I = [[I11,-I21,-I31],...]).
    c.inertia << i11, -i21, -i31, -i21, i22, -i32, -i31, -i32, i33;
    if (c.mass < 0) f.fail(4, "mass must not be negative");
    c.where = f.card().where;
    insert_unique(m.masses, c.id, c, f);
  }

  void rbe2(const CardFields& f) {
    Rbe2 r;
    r.id = positive_id(f, 1, "EID");
    r.gn = positive_id(f, 2, "GN");
    r.cm = parse_components(f, 3, "CM", false);
    if (r.cm.empty()) f.fail(3, "CM is required");
    // GM list from field 4; a trailing real is ALPHA (thermal), ignored.
    for (size_t i = 4; i < f.size(); ++i) {
      if (f.blank(i)) continue;
      if (f.is_real(i)) break;
      if (f.raw(i) == "THRU") {
        if (r.gm.empty()) f.fail(i, "GM: THRU without a start");
        int a = r.gm.back(), b = static_cast<int>(f.integer(i + 1, "GM"));
        for (int k = a + 1; k <= b; ++k) r.gm.push_back(k);
        ++i;
        continue;
      }
      r.gm.push_back(static_cast<int>(f.integer(i, "GM")));
    }
    if (r.gm.empty()) f.fail(4, "no dependent grids (GM)");
    r.where = f.card().where;
    insert_unique(m.rbe2s, r.id, r, f);
  }

  void rbe3(const CardFields& f) {
    Rbe3 r;
    r.id = positive_id(f, 1, "EID");
    r.refgrid = positive_id(f, 3, "REFGRID");
    r.refc = parse_components(f, 4, "REFC", false);
    if (r.refc.empty()) f.fail(4, "REFC is required");
    size_t i = 5;
    Rbe3::Group* g = nullptr;
    enum { Groups, Um, Alpha } mode = Groups;
    while (i < f.size()) {
      if (f.blank(i)) {
        ++i;
        continue;
      }
      const std::string& s = f.raw(i);
      if (s == "UM") {
        mode = Um;
        i = (i - 1) / 8 * 8 + 2;  // UM entries start in field 3 of its line
        continue;
      }
      if (s == "ALPHA" || s == "SCALE") {
        mode = Alpha;
        break;
      }
      if (mode == Groups) {
        if (f.is_real(i)) {
          r.groups.push_back({f.real(i, "WT"), parse_components(f, i + 1, "C", false), {}});
          g = &r.groups.back();
          if (g->c.empty()) f.fail(i + 1, "component list C is required after a weight");
          i += 2;
          continue;
        }
        if (!g) f.fail(i, "a weight (real) must precede the grids");
        g->grids.push_back(static_cast<int>(f.integer(i, "G")));
        ++i;
      } else if (mode == Um) {
        int gid = static_cast<int>(f.integer(i, "GM"));
        r.um.emplace_back(gid, parse_components(f, i + 1, "CM", false));
        i += 2;
      }
    }
    if (r.groups.empty()) f.fail(5, "no independent grids");
    for (auto& gr : r.groups)
      if (gr.grids.empty()) f.fail(5, "a weight group has no grids");
    r.where = f.card().where;
    insert_unique(m.rbe3s, r.id, r, f);
  }

  void spc(const CardFields& f) {
    int sid = positive_id(f, 1, "SID");
    for (size_t base : {size_t(2), size_t(5)}) {
      if (f.blank(base)) continue;
      SpcEntry e;
      e.sid = sid;
      e.grid = positive_id(f, base, "G");
      e.components = parse_components(f, base + 1, "C", true);
      e.value = f.real_or(base + 2, "D", 0);
      e.where = f.card().where;
      m.spcs.push_back(e);
    }
  }

  void spc1(const CardFields& f) {
    int sid = positive_id(f, 1, "SID");
    std::string c = parse_components(f, 2, "C", false);
    if (c.empty()) f.fail(2, "C is required");
    auto ids = id_list(f, 3, "G");
    if (ids.empty()) f.fail(3, "no grids");
    for (int gid : ids) m.spcs.push_back({sid, gid, c, 0.0, f.card().where});
  }

  void spcadd(const CardFields& f) {
    SpcAdd s;
    s.sid = positive_id(f, 1, "SID");
    s.sets = id_list(f, 2, "S");
    s.where = f.card().where;
    insert_unique(m.spcadds, s.sid, s, f);
  }

  void force(const CardFields& f, bool moment) {
    NodalLoad l;
    l.moment = moment;
    l.sid = positive_id(f, 1, "SID");
    l.grid = positive_id(f, 2, "G");
    l.cid = static_cast<int>(f.integer_or(3, "CID", 0));
    l.scale = f.real(4, "F");
    l.n = vec3(f, 5, "N1", "N2", "N3");
    l.where = f.card().where;
    m.nodal_loads.push_back(l);
  }

  void load(const CardFields& f) {
    LoadCombination c;
    c.sid = positive_id(f, 1, "SID");
    c.scale = f.real(2, "S");
    for (size_t i = 3; i + 1 < f.size() + 1; i += 2) {
      if (f.blank(i)) continue;
      c.terms.emplace_back(f.real(i, "Si"), positive_id(f, i + 1, "Li"));
    }
    c.where = f.card().where;
    insert_unique(m.load_combinations, c.sid, c, f);
  }

  void grav(const CardFields& f) {
    GravLoad g;
    g.sid = positive_id(f, 1, "SID");
    g.cid = static_cast<int>(f.integer_or(2, "CID", 0));
    g.scale = f.real(3, "A");
    g.n = vec3(f, 4, "N1", "N2", "N3");
    if (g.n.norm() == 0) f.fail(4, "direction (N1, N2, N3) is zero");
    g.where = f.card().where;
    m.gravs.push_back(g);
  }

  void aset1(const CardFields& f, std::set<DofRef>& target) {
    std::string c = parse_components(f, 1, "C", true);
    if (c.empty() && &target == &m.qset) c = "0";  // QSET1,0,...: SPOINTs (the modal coordinates)
    for (int gid : id_list(f, 2, "G"))
      for (char ch : c) {
        target.insert({gid, ch - '0'});
        if (&target == &m.aset) m.aset_card.emplace(DofRef{gid, ch - '0'}, f.card().where.str() + ": ASET1");
      }
  }

  void aset(const CardFields& f) {
    for (size_t i = 1; i + 1 < f.size() + 1; i += 2) {
      if (f.blank(i)) continue;
      int gid = positive_id(f, i, "ID");
      for (char ch : parse_components(f, i + 1, "C", true)) {
        m.aset.insert({gid, ch - '0'});
        m.aset_card.emplace(DofRef{gid, ch - '0'}, f.card().where.str() + ": ASET");
      }
    }
  }

  void set1(const CardFields& f) {
    int sid = positive_id(f, 1, "SID");
    size_t first = f.raw(2) == "SKIN" ? 3 : 2;
    if (m.set1.count(sid)) f.fail("duplicate id " + std::to_string(sid));
    m.set1[sid] = id_list(f, first, "ID");
  }

  void eigrl(const CardFields& f) {
    EigrlCard e;
    e.sid = positive_id(f, 1, "SID");
    if (!f.blank(2)) e.v1 = f.real(2, "V1");
    if (!f.blank(3)) e.v2 = f.real(3, "V2");
    e.nd = static_cast<int>(f.integer_or(4, "ND", 0));
    e.norm = f.string_or(8, "NORM", "MASS");
    if (e.nd < 0) f.fail(4, "ND must not be negative");
    if (e.v1 && e.v2 && *e.v1 > *e.v2) f.fail(3, fmt::format("V2 = {} is below V1 = {}: the range is empty", *e.v2, *e.v1));
    if (e.norm != "MASS" && e.norm != "MAX") f.fail(8, "NORM must be MASS or MAX");
    e.where = f.card().where;
    insert_unique(m.eigrls, e.sid, e, f);
  }

  void param(const CardFields& f) {
    std::string name = f.string_or(1, "N", "");
    if (name.empty()) f.fail(1, "parameter name is blank");
    std::string value = f.raw(2);
    // ALPHA1, ALPHA2 (Rayleigh damping), G and W3 (structural damping as G/W3 K): transient only.
    static const std::set<std::string> honoured = {"WTMASS", "COUPMASS", "GRDPNT", "AUTOSPC", "K6ROT",
                                                   "ALPHA1", "ALPHA2", "G",     "W3"};
    if (honoured.count(name)) {
      if (value.empty()) f.fail(2, "PARAM " + name + " needs a value");
      if (name == "WTMASS" || name == "K6ROT" || name == "ALPHA1" || name == "ALPHA2" || name == "G" || name == "W3") {
        if (!parse_nastran_real(value)) f.fail(2, "PARAM " + name + ": expected a real, got '" + value + "'");
      } else if (name == "AUTOSPC") {
        if (value != "YES" && value != "NO") f.fail(2, "PARAM AUTOSPC must be YES or NO");
      } else if (!parse_nastran_int(value)) {
        f.fail(2, "PARAM " + name + ": expected an integer, got '" + value + "'");
      }
    } else {
      m.ignored_cards["PARAM," + name]++;
    }
    m.params[name] = value;
  }
};

void resolve_coordinates(Builder& b) {
  Model& m = b.m;
  m.coords[0] = CoordSystem{};
  // Resolve CORD2x (which may reference another system) and CORD1R (grids) until done.
  std::map<int, const BulkCard*> todo2(b.pending_cord2.begin(), b.pending_cord2.end());
  std::map<int, const BulkCard*> todo1;
  for (auto& [id, c] : b.pending_cord1) {
    if (todo2.count(id) || todo1.count(id)) {
      CardFields f(*c);
      f.fail(fmt::format("duplicate coordinate system {}", id));
    }
    todo1[id] = c;
  }
  // Grids in the basic system are resolvable early; grids in other systems wait.
  auto grid_basic = [&](int gid, const CardFields& f) -> std::optional<Vec3> {
    auto it = m.grids.find(gid);
    if (it == m.grids.end()) f.fail(fmt::format("GRID {} is not defined", gid));
    if (it->second.cp == 0) return it->second.x_input;
    auto cs = m.coords.find(it->second.cp);
    if (cs == m.coords.end()) return std::nullopt;
    return cs->second.to_basic(it->second.x_input);
  };
  bool progress = true;
  while ((!todo2.empty() || !todo1.empty()) && progress) {
    progress = false;
    for (auto it = todo2.begin(); it != todo2.end();) {
      CardFields f(*it->second);
      int rid = static_cast<int>(f.integer_or(2, "RID", 0));
      auto r = m.coords.find(rid);
      if (r == m.coords.end()) {
        if (!todo2.count(rid) && !todo1.count(rid))
          f.fail(2, fmt::format("reference system RID {} is not defined", rid));
        ++it;
        continue;
      }
      Vec3 a = r->second.to_basic(b.vec3(f, 3, "A1", "A2", "A3"));
      Vec3 bb = r->second.to_basic(b.vec3(f, 6, "B1", "B2", "B3"));
      Vec3 c = r->second.to_basic(b.vec3(f, 9, "C1", "C2", "C3"));
      if ((bb - a).norm() == 0 || (bb - a).cross(c - a).norm() < 1e-12 * (bb - a).norm() * (c - a).norm() ||
          (c - a).norm() == 0)
        f.fail(3, "points A, B and C are collinear");
      const std::string& n = f.name();
      auto type = n == "CORD2R" ? CoordSystem::Type::Rectangular
                  : n == "CORD2C" ? CoordSystem::Type::Cylindrical
                                  : CoordSystem::Type::Spherical;
      m.coords[it->first] = CoordSystem::from_points(it->first, type, a, bb, c);
      it = todo2.erase(it);
      progress = true;
    }
    for (auto it = todo1.begin(); it != todo1.end();) {
      CardFields f(*it->second);
      size_t base = f.is_integer(1) && f.integer(1, "CID") == it->first ? 1 : 5;
      std::optional<Vec3> p[3];
      bool ready = true;
      for (int k = 0; k < 3; ++k) {
        p[k] = grid_basic(b.positive_id(f, base + 1 + k, "G"), f);
        ready = ready && p[k].has_value();
      }
      if (!ready) {
        ++it;
        continue;
      }
      if ((*p[1] - *p[0]).cross(*p[2] - *p[0]).norm() == 0) f.fail(base + 1, "grids G1, G2, G3 are collinear");
      m.coords[it->first] =
          CoordSystem::from_points(it->first, CoordSystem::Type::Rectangular, *p[0], *p[1], *p[2]);
      it = todo1.erase(it);
      progress = true;
    }
  }
  if (!todo2.empty() || !todo1.empty()) {
    const BulkCard* c = !todo2.empty() ? todo2.begin()->second : todo1.begin()->second;
    CardFields f(*c);
    f.fail("coordinate systems reference each other in a cycle");
  }
  for (auto& [id, g] : m.grids) {
    auto cs = m.coords.find(g.cp);
    if (cs == m.coords.end()) throw InputError(g.where, "GRID", id, fmt::format("CP {} is not defined", g.cp));
    g.x = cs->second.to_basic(g.x_input);
    if (!m.coords.count(g.cd)) throw InputError(g.where, "GRID", id, fmt::format("CD {} is not defined", g.cd));
  }
}

// Cross-reference checks and derived section properties.
void check_references(Model& m) {
  auto mat = [&](int mid, const SourceLocation& w, const char* card, int id) -> const Material& {
    auto it = m.materials.find(mid);
    if (it == m.materials.end()) throw InputError(w, card, id, fmt::format("MAT {} is not defined", mid));
    return it->second;
  };
  for (auto& [id, p] : m.beam_props) {
    const char* card = p.kind == BeamProperty::Kind::PBAR    ? "PBAR"
                       : p.kind == BeamProperty::Kind::PBARL ? "PBARL"
                       : p.kind == BeamProperty::Kind::PBEAM ? "PBEAM"
                                                             : "PBEAML";
    const Material& mt = mat(p.mid, p.where, card, id);
    if (!p.dims.empty()) {
      // PBARL/PBEAML: section properties at each station from its dimensions.
      for (size_t k = 0; k < p.dims.size(); ++k) {
        SectionProperties sp;
        try {
          sp = section_properties(p.section_type, p.dims[k].second, mt.nu);
        } catch (const std::invalid_argument& e) {
          throw InputError(p.where, card, id, e.what());
        }
        BeamSection& s = p.stations[k].second;
        s.A = sp.A;
        s.I1 = sp.I1;
        s.I2 = sp.I2;
        s.I12 = sp.I12;
        s.J = sp.J;
        p.k1 = sp.k1;
        p.k2 = sp.k2;
      }
      if (p.kind == BeamProperty::Kind::PBARL) p.stations[1].second = p.stations[0].second;
      p.end_a = p.stations.front().second;
      p.end_b = p.stations.back().second;
    }
  }
  for (auto& [id, e] : m.beams) {
    const char* card = e.cbeam ? "CBEAM" : "CBAR";
    auto it = m.beam_props.find(e.pid);
    if (it == m.beam_props.end())
      throw InputError(e.where, card, id, fmt::format("property {} is not defined", e.pid));
    if (e.cbeam && !it->second.is_beam())
      throw InputError(e.where, card, id, fmt::format("property {} is a PBAR/PBARL; CBEAM needs PBEAM or PBEAML", e.pid));
    if (!e.cbeam && it->second.is_beam())
      throw InputError(e.where, card, id, fmt::format("property {} is a PBEAM/PBEAML; CBAR needs PBAR or PBARL", e.pid));
    m.grid(e.ga, e.where, card, id);
    m.grid(e.gb, e.where, card, id);
    if (e.g0) {
      m.grid(e.g0, e.where, card, id);
      if (e.g0 == e.ga || e.g0 == e.gb) throw InputError(e.where, card, id, "G0 must differ from GA and GB");
    }
  }
  for (auto& [id, e] : m.rods) {
    m.grid(e.ga, e.where, e.conrod ? "CONROD" : "CROD", id);
    m.grid(e.gb, e.where, e.conrod ? "CONROD" : "CROD", id);
    if (e.conrod) {
      mat(e.own.mid, e.where, "CONROD", id);
    } else {
      auto it = m.rod_props.find(e.pid);
      if (it == m.rod_props.end()) throw InputError(e.where, "CROD", id, fmt::format("property {} is not defined", e.pid));
      mat(it->second.mid, it->second.where, "PROD", it->second.id);
    }
  }
  for (auto& [id, e] : m.springs) {
    const char* card = e.has_own_k ? "CELAS2" : "CELAS1";
    if (e.g1) m.grid(e.g1, e.where, card, id);
    if (e.g2) m.grid(e.g2, e.where, card, id);
    if (!e.has_own_k) {
      auto it = m.spring_props.find(e.pid);
      if (it == m.spring_props.end()) throw InputError(e.where, card, id, fmt::format("property {} is not defined", e.pid));
      e.k = it->second.k;
    }
  }
  for (auto& [id, e] : m.bushes) {
    m.grid(e.ga, e.where, "CBUSH", id);
    if (e.gb) m.grid(e.gb, e.where, "CBUSH", id);
    if (!m.bush_props.count(e.pid)) throw InputError(e.where, "CBUSH", id, fmt::format("property {} is not defined", e.pid));
    if (e.cid && *e.cid >= 0 && !m.coords.count(*e.cid))
      throw InputError(e.where, "CBUSH", id, fmt::format("CID {} is not defined", *e.cid));
  }
  for (auto& [id, c] : m.masses) {
    m.grid(c.g, c.where, "CONM2", id);
    if (c.cid != -1 && !m.coords.count(c.cid)) throw InputError(c.where, "CONM2", id, fmt::format("CID {} is not defined", c.cid));
  }
  for (auto& [id, r] : m.rbe2s) {
    m.grid(r.gn, r.where, "RBE2", id);
    for (int g : r.gm) m.grid(g, r.where, "RBE2", id);
  }
  for (auto& [id, r] : m.rbe3s) {
    m.grid(r.refgrid, r.where, "RBE3", id);
    for (auto& g : r.groups)
      for (int gid : g.grids) m.grid(gid, r.where, "RBE3", id);
  }
  for (auto& s : m.spcs) m.grid(s.grid, s.where, "SPC", s.sid);
  for (auto& l : m.nodal_loads) {
    const char* card = l.moment ? "MOMENT" : "FORCE";
    m.grid(l.grid, l.where, card, l.sid);
    if (!m.coords.count(l.cid)) throw InputError(l.where, card, l.sid, fmt::format("CID {} is not defined", l.cid));
  }
  for (auto& g : m.gravs)
    if (!m.coords.count(g.cid)) throw InputError(g.where, "GRAV", g.sid, fmt::format("CID {} is not defined", g.cid));
}

}  // namespace

Model build_model(const Deck& deck) {
  Model m;
  m.source = deck.path;
  m.executive = deck.executive;
  m.case_control = deck.case_control;
  Builder b{m, {}, {}};
  using Handler = CardHandler;
  std::map<std::string, Handler> handlers = {
      {"GRID", [&](const CardFields& f) { b.grid(f); }},
      {"CORD2R", [&](const CardFields& f) { b.cord2(f); }},
      {"CORD2C", [&](const CardFields& f) { b.cord2(f); }},
      {"CORD2S", [&](const CardFields& f) { b.cord2(f); }},
      {"CORD1R", [&](const CardFields& f) { b.cord1r(f); }},
      {"MAT1", [&](const CardFields& f) { b.mat1(f); }},
      {"PBAR", [&](const CardFields& f) { b.pbar(f); }},
      {"PBARL", [&](const CardFields& f) { b.pbarl(f); }},
      {"PBEAM", [&](const CardFields& f) { b.pbeam(f); }},
      {"PBEAML", [&](const CardFields& f) { b.pbeaml(f); }},
      {"CBAR", [&](const CardFields& f) { b.cbar(f, false); }},
      {"CBEAM", [&](const CardFields& f) { b.cbar(f, true); }},
      {"PROD", [&](const CardFields& f) { b.prod(f); }},
      {"CROD", [&](const CardFields& f) { b.crod(f); }},
      {"CONROD", [&](const CardFields& f) { b.conrod(f); }},
      {"PELAS", [&](const CardFields& f) { b.pelas(f); }},
      {"CELAS1", [&](const CardFields& f) { b.celas(f, false); }},
      {"CELAS2", [&](const CardFields& f) { b.celas(f, true); }},
      {"PBUSH", [&](const CardFields& f) { b.pbush(f); }},
      {"CBUSH", [&](const CardFields& f) { b.cbush(f); }},
      {"CONM2", [&](const CardFields& f) { b.conm2(f); }},
      {"RBE2", [&](const CardFields& f) { b.rbe2(f); }},
      {"RBE3", [&](const CardFields& f) { b.rbe3(f); }},
      {"SPC", [&](const CardFields& f) { b.spc(f); }},
      {"SPC1", [&](const CardFields& f) { b.spc1(f); }},
      {"SPCADD", [&](const CardFields& f) { b.spcadd(f); }},
      {"FORCE", [&](const CardFields& f) { b.force(f, false); }},
      {"MOMENT", [&](const CardFields& f) { b.force(f, true); }},
      {"LOAD", [&](const CardFields& f) { b.load(f); }},
      {"GRAV", [&](const CardFields& f) { b.grav(f); }},
      {"ASET", [&](const CardFields& f) { b.aset(f); }},
      {"ASET1", [&](const CardFields& f) { b.aset1(f, m.aset); }},
      {"QSET1", [&](const CardFields& f) { b.aset1(f, m.qset); }},
      {"SET1", [&](const CardFields& f) { b.set1(f); }},
      {"EIGRL", [&](const CardFields& f) { b.eigrl(f); }},
      {"PARAM", [&](const CardFields& f) { b.param(f); }},
  };
  add_shell_solid_handlers(m, handlers);
  add_dynamics_handlers(m, handlers);
  for (const auto& card : deck.cards) {
    CardFields f(card);
    auto h = handlers.find(card.name);
    if (h != handlers.end()) {
      h->second(f);
    } else if (kNoEffect.count(card.name)) {
      m.ignored_cards[card.name]++;
    } else {
      f.fail("card " + card.name + " is not supported by flexrom");
    }
  }
  resolve_coordinates(b);
  check_references(m);
  check_shell_solid_references(m);
  check_dynamics_references(m);
  m.quality_warnings = element_quality_warnings(m);  // throws on a non-positive Jacobian
  return m;
}

Model read_model(const std::string& path, const ReadOptions& options) {
  return build_model(read_deck(path, options.deck));
}

Model read_model_text(const std::string& text, const std::string& name, const ReadOptions& options) {
  return build_model(read_deck_text(text, name, options.deck));
}

std::string ignored_cards_summary(const Model& m) {
  if (m.ignored_cards.empty()) return {};
  int total = 0;
  std::string list;
  for (const auto& [name, n] : m.ignored_cards) {
    total += n;
    list += (list.empty() ? "" : ", ") + fmt::format("{} ({})", name, n);
  }
  return fmt::format("ignored {} card{} without effect on the analysis: {}", total, total == 1 ? "" : "s", list);
}

}  // namespace flexrom::core
