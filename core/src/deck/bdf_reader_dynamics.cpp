// Transient-response bulk data cards -> core::Model (MSC Nastran Quick Reference Guide formats;
// dynamic_cards.h lists the fields). What is not supported is an error that names the field:
// gap friction and transverse stiffness (KT, MU1, MU2), enforced motion (TLOAD TYPE 1-3, US0,
// VS0), DELAY cards (a DELAY given as an id), scalar points in TIC and DAREA.
#include "deck/bdf_reader_dynamics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace flexrom::core {

double TimeStepControl::duration() const {
  double t = 0;
  for (const auto& s : segments) t += double(s.steps) * s.dt;
  return t;
}

// Nastran's TABLED1 algorithm: y = y_T(x), linear interpolation within the table, linear
// extrapolation from the two first or two last points outside it (EXTRAP = 1: the end value);
// a LOG axis interpolates the logarithm. At a discontinuity (x_k = x_{k+1}) the mean of y_k, y_{k+1}.
double DynamicTable::operator()(double t) const {
  const size_t n = x.size();
  if (n == 1) return y[0];
  auto interp = [&](size_t a, size_t b, double tt) {
    double xa = x[a], xb = x[b], ya = y[a], yb = y[b];
    if (xb == xa) return 0.5 * (ya + yb);
    if (log_x) {
      xa = std::log(xa), xb = std::log(xb), tt = std::log(tt);
    }
    double w = (tt - xa) / (xb - xa);
    if (log_y) return std::exp(std::log(ya) + w * (std::log(yb) - std::log(ya)));
    return ya + w * (yb - ya);
  };
  if (t <= x.front()) {
    if (t == x.front() && n > 1 && x[1] == x[0]) return 0.5 * (y[0] + y[1]);
    return flat ? y.front() : interp(0, 1, t);
  }
  if (t >= x.back()) {
    if (t == x.back() && x[n - 2] == x[n - 1]) return 0.5 * (y[n - 2] + y[n - 1]);
    return flat ? y.back() : interp(n - 2, n - 1, t);
  }
  size_t k = size_t(std::upper_bound(x.begin(), x.end(), t) - x.begin());  // x[k-1] <= t < x[k]
  if (x[k - 1] == t && k >= 2 && x[k - 2] == t) return 0.5 * (y[k - 2] + y[k - 1]);
  return interp(k - 1, k, t);
}

namespace {

struct DynamicsReader {
  Model& m;

  template <class Map>
  void insert_unique(Map& map, int id, typename Map::mapped_type value, const CardFields& f) {
    auto [it, fresh] = map.emplace(id, std::move(value));
    if (!fresh) f.fail(fmt::format("duplicate id {} (first defined at {})", id, it->second.where.str()));
  }

  int positive_id(const CardFields& f, size_t i, const char* label) {
    long v = f.integer(i, label);
    if (v <= 0) f.fail(i, fmt::format("{} must be a positive integer, got {}", label, v));
    return static_cast<int>(v);
  }

  // A grid component 1..6 (TIC, DAREA): scalar points (0 or blank) are not supported.
  int grid_component(const CardFields& f, size_t i, const char* label) {
    if (f.blank(i) || f.raw(i) == "0")
      f.fail(i, fmt::format("{}: scalar points (component 0 or blank) are not supported; give a grid component 1-6",
                            label));
    long c = f.integer(i, label);
    if (c < 1 || c > 6) f.fail(i, fmt::format("{} must be a component 1-6, got {}", label, c));
    return static_cast<int>(c);
  }

  void cgap(const CardFields& f) {
    GapCard g;
    g.id = positive_id(f, 1, "EID");
    g.pid = static_cast<int>(f.integer_or(2, "PID", g.id));
    g.ga = positive_id(f, 3, "GA");
    g.gb = static_cast<int>(f.integer_or(4, "GB", 0));
    if (g.gb < 0) f.fail(4, "GB must be a grid id or blank (grounded)");
    if (g.ga == g.gb) f.fail(4, "GA and GB are the same grid (coincident points need two grids and a CID)");
    if (f.is_integer(5) && f.blank(6) && f.blank(7)) {
      g.g0 = static_cast<int>(f.integer(5, "G0"));
      if (g.g0 <= 0) f.fail(5, "G0 must be a positive grid id");
    } else if (!f.blank(5) || !f.blank(6) || !f.blank(7)) {
      g.v = Eigen::Vector3d(f.real_or(5, "X1", 0), f.real_or(6, "X2", 0), f.real_or(7, "X3", 0));
    }
    if (!f.blank(8)) {
      long cid = f.integer(8, "CID");
      if (cid < 0) f.fail(8, "CID must be >= 0");
      g.cid = static_cast<int>(cid);
    }
    if (!g.gb && !g.cid) f.fail(4, "a grounded gap (GB blank) needs CID for its axis");
    g.where = f.card().where;
    insert_unique(m.gaps, g.id, g, f);
  }

  void pgap(const CardFields& f) {
    GapProperty p;
    p.id = positive_id(f, 1, "PID");
    if (f.raw(2) == "AUTO") f.fail(2, "U0 = AUTO is not supported: give the opening");
    p.u0 = f.real_or(2, "U0", 0);
    p.f0 = f.real_or(3, "F0", 0);
    p.ka = f.real(4, "KA");
    if (!(p.ka > 0) || !std::isfinite(p.ka)) f.fail(4, fmt::format("KA must be > 0, got {}", p.ka));
    p.kb = f.real_or(5, "KB", 1e-14 * p.ka);
    if (!(p.kb >= 0)) f.fail(5, fmt::format("KB must be >= 0, got {}", p.kb));
    double mu1 = f.real_or(7, "MU1", 0), mu2 = f.real_or(8, "MU2", 0);
    double kt = f.real_or(6, "KT", mu1 * p.ka);
    if (kt != 0 || mu1 != 0 || mu2 != 0)
      f.fail(kt != 0 && f.blank(7) ? 6 : 7,
             "transverse stiffness (KT) and friction (MU1, MU2) are not supported yet: flexrom's gap is axial only "
             "(leave KT, MU1, MU2 blank or 0)");
    p.tmax = f.real_or(9, "TMAX", 0);
    p.mar = f.real_or(10, "MAR", 100);
    p.trmin = f.real_or(11, "TRMIN", 0.001);
    p.where = f.card().where;
    insert_unique(m.gap_props, p.id, p, f);
  }

  void tic(const CardFields& f) {
    InitialCondition c;
    c.sid = positive_id(f, 1, "SID");
    c.grid = positive_id(f, 2, "G");
    c.component = grid_component(f, 3, "C");
    c.u0 = f.real_or(4, "U0", 0);
    c.v0 = f.real_or(5, "V0", 0);
    c.where = f.card().where;
    m.initial_conditions.push_back(c);
  }

  void darea(const CardFields& f) {
    int sid = positive_id(f, 1, "SID");
    for (size_t base : {size_t(2), size_t(5)}) {
      if (f.blank(base) && f.blank(base + 1) && f.blank(base + 2)) continue;
      int grid = positive_id(f, base, "P");
      std::string comps = parse_components(f, base + 1, "C", false);
      if (comps.empty()) grid_component(f, base + 1, "C");  // blank: the scalar-point error
      double a = f.real(base + 2, "A");
      for (char c : comps) m.dareas.push_back({sid, grid, c - '0', a, f.card().where});
    }
  }

  void dload(const CardFields& f) {
    DynamicLoadCombination c;
    c.sid = positive_id(f, 1, "SID");
    c.scale = f.real(2, "S");
    for (size_t i = 3; i < f.size(); i += 2) {
      if (f.blank(i) && f.blank(i + 1)) continue;
      c.terms.emplace_back(f.real(i, "Si"), positive_id(f, i + 1, "Li"));
    }
    if (c.terms.empty()) f.fail(3, "no load sets (S1, L1)");
    c.where = f.card().where;
    insert_unique(m.dloads, c.sid, c, f);
  }

  // Shared by TLOAD1 and TLOAD2: SID, EXCITEID, DELAY (a real τ; DELAY cards are not read), TYPE.
  void tload_header(const CardFields& f, TransientLoadCard& t) {
    t.sid = positive_id(f, 1, "SID");
    t.excite = positive_id(f, 2, "EXCITEID");
    if (f.is_integer(3) && f.integer(3, "DELAY") != 0)
      f.fail(3, "DELAY given as a DELAY card id is not supported: give the delay as a real (e.g. 0.01)");
    t.delay = f.is_integer(3) ? 0.0 : f.real_or(3, "DELAY", 0);
    const std::string type = f.raw(4);
    static const std::vector<std::string> load = {"", "0", "LOAD", "LOA", "LO", "L"};
    if (std::find(load.begin(), load.end(), type) == load.end())
      f.fail(4, "TYPE '" + type + "': enforced displacement, velocity or acceleration is not supported (TYPE 0 = LOAD)");
    t.where = f.card().where;
  }

  void enforced_motion_blank(const CardFields& f, size_t us0, size_t vs0) {
    if (f.real_or(us0, "US0", 0) != 0 || f.real_or(vs0, "VS0", 0) != 0)
      f.fail(us0, "US0 and VS0 (enforced-motion initial values) are not supported");
  }

  void tload1(const CardFields& f) {
    TransientLoadCard t;
    t.form = TransientLoadCard::Form::Table;
    tload_header(f, t);
    t.tid = positive_id(f, 5, "TID");
    enforced_motion_blank(f, 6, 7);
    insert_tload(t, f);
  }

  void tload2(const CardFields& f) {
    TransientLoadCard t;
    t.form = TransientLoadCard::Form::Analytic;
    tload_header(f, t);
    t.t1 = f.real_or(5, "T1", 0);
    t.t2 = f.real_or(6, "T2", 0);
    if (!(t.t2 > t.t1)) f.fail(6, fmt::format("T2 ({}) must exceed T1 ({})", t.t2, t.t1));
    t.frequency = f.real_or(7, "F", 0);
    t.phase_deg = f.real_or(8, "P", 0);
    t.c = f.real_or(9, "C", 0);
    t.b = f.real_or(10, "B", 0);
    if (t.frequency < 0) f.fail(7, "F must be >= 0");
    enforced_motion_blank(f, 11, 12);
    insert_tload(t, f);
  }

  void insert_tload(const TransientLoadCard& t, const CardFields& f) {
    auto [it, fresh] = m.tloads.emplace(t.sid, t);
    if (!fresh)
      f.fail(1, fmt::format("SID {} is already used by the {} at {} (TLOAD1/TLOAD2 SIDs must be unique)", t.sid,
                            it->second.card(), it->second.where.str()));
  }

  void tabled1(const CardFields& f) {
    DynamicTable t;
    t.id = positive_id(f, 1, "TID");
    auto axis = [&](size_t i, const char* label) {
      std::string s = f.string_or(i, label, "LINEAR");
      if (s != "LINEAR" && s != "LOG") f.fail(i, std::string(label) + " must be LINEAR or LOG, got '" + s + "'");
      return s == "LOG";
    };
    t.log_x = axis(2, "XAXIS");
    t.log_y = axis(3, "YAXIS");
    long extrap = f.integer_or(4, "EXTRAP", 0);
    if (extrap != 0 && extrap != 1) f.fail(4, "EXTRAP must be 0 (linear extrapolation) or 1 (end values)");
    t.flat = extrap == 1;
    bool ended = false;
    for (size_t i = 9; i < f.size(); i += 2) {
      if (f.raw(i) == "ENDT" || f.raw(i + 1) == "ENDT") {
        ended = true;
        break;
      }
      if (f.raw(i) == "SKIP" || f.raw(i + 1) == "SKIP") continue;
      if (f.blank(i) && f.blank(i + 1)) continue;
      t.x.push_back(f.real(i, "x"));
      t.y.push_back(f.real(i + 1, "y"));
      size_t n = t.x.size();
      if ((t.log_x && !(t.x.back() > 0)) || (t.log_y && !(t.y.back() > 0)))
        f.fail(i, "a LOG axis needs positive values");
      if (n >= 3 && t.x[n - 1] == t.x[n - 2] && t.x[n - 2] == t.x[n - 3])
        f.fail(i, fmt::format("three points at x = {} (a discontinuity takes two)", t.x.back()));
    }
    if (!ended) f.fail("the table has no ENDT");
    if (t.x.empty()) f.fail(9, "the table has no points");
    // Nastran accepts x in ascending or descending order, not both.
    if (t.x.size() > 1 && t.x.front() > t.x.back()) {
      std::reverse(t.x.begin(), t.x.end());
      std::reverse(t.y.begin(), t.y.end());
    }
    for (size_t k = 1; k < t.x.size(); ++k)
      if (t.x[k] < t.x[k - 1]) f.fail(9, fmt::format("x must be in ascending or descending order (x = {} after {})",
                                                     t.x[k], t.x[k - 1]));
    t.where = f.card().where;
    insert_unique(m.dynamic_tables, t.id, t, f);
  }

  void tstepnl(const CardFields& f) {
    TimeStepControl c;
    c.nonlinear = true;
    c.id = positive_id(f, 1, "ID");
    TimeStepControl::Segment s;
    s.steps = f.integer(2, "NDT");
    s.dt = f.real(3, "DT");
    s.every = f.integer_or(4, "NO", 1);
    if (s.steps < 1) f.fail(2, "NDT must be >= 1");
    if (!(s.dt > 0) || !std::isfinite(s.dt)) f.fail(3, "DT must be > 0");
    if (s.every < 1) f.fail(4, "NO must be >= 1");
    c.segments.push_back(s);
    c.method = f.string_or(5, "METHOD", "ADAPT");
    static const std::vector<std::string> methods = {"ADAPT", "AUTO", "TSTEP", "ITER", "SEMI", "FNT", "PFNT"};
    if (std::find(methods.begin(), methods.end(), c.method) == methods.end())
      f.fail(5, "METHOD must be ADAPT, AUTO, TSTEP, ITER, SEMI, FNT or PFNT, got '" + c.method + "'");
    long it = f.integer_or(7, "MAXITER", 10);
    if (it == 0) f.fail(7, "MAXITER must not be 0");
    c.max_iterations = int(std::abs(it));
    c.epsu = f.real_or(9, "EPSU", 1e-2);
    c.epsp = f.real_or(10, "EPSP", 1e-3);
    c.epsw = f.real_or(11, "EPSW", 1e-6);
    c.max_bisections = int(f.integer_or(17, "MAXBIS", 5));
    c.where = f.card().where;
    insert_unique(m.nonlinear_time_steps, c.id, c, f);
  }

  void tstep(const CardFields& f) {
    TimeStepControl c;
    c.id = positive_id(f, 1, "SID");
    for (size_t base = 2; base < f.size(); base += 8) {
      if (f.blank(base) && f.blank(base + 1) && f.blank(base + 2)) continue;
      TimeStepControl::Segment s;
      s.steps = f.integer(base, "N");
      s.dt = f.real(base + 1, "DT");
      s.every = f.integer_or(base + 2, "NO", 1);
      if (s.steps < 1) f.fail(base, "N must be >= 1");
      if (!(s.dt > 0) || !std::isfinite(s.dt)) f.fail(base + 1, "DT must be > 0");
      if (s.every < 1) f.fail(base + 2, "NO must be >= 1");
      c.segments.push_back(s);  // continuation lines hold N, DT, NO in fields 3-5 (flat 8k+2..8k+4)
    }
    if (c.segments.empty()) f.fail(2, "no time steps (N, DT)");
    c.where = f.card().where;
    insert_unique(m.time_steps, c.id, c, f);
  }
};

bool static_load_set(const Model& m, int sid) {
  for (const auto& l : m.nodal_loads)
    if (l.sid == sid) return true;
  for (const auto& g : m.gravs)
    if (g.sid == sid) return true;
  return m.load_combinations.count(sid) > 0;
}

}  // namespace

void add_dynamics_handlers(Model& m, std::map<std::string, CardHandler>& h) {
  auto r = std::make_shared<DynamicsReader>(DynamicsReader{m});
  h["CGAP"] = [r](const CardFields& f) { r->cgap(f); };
  h["PGAP"] = [r](const CardFields& f) { r->pgap(f); };
  h["TIC"] = [r](const CardFields& f) { r->tic(f); };
  h["DAREA"] = [r](const CardFields& f) { r->darea(f); };
  h["DLOAD"] = [r](const CardFields& f) { r->dload(f); };
  h["TLOAD1"] = [r](const CardFields& f) { r->tload1(f); };
  h["TLOAD2"] = [r](const CardFields& f) { r->tload2(f); };
  h["TABLED1"] = [r](const CardFields& f) { r->tabled1(f); };
  h["TSTEPNL"] = [r](const CardFields& f) { r->tstepnl(f); };
  h["TSTEP"] = [r](const CardFields& f) { r->tstep(f); };
}

void check_dynamics_references(const Model& m) {
  double size = 0;
  for (const auto& [id, g] : m.grids) size = std::max(size, g.x.norm());
  const double coincident = 1e-9 * std::max(size, 1.0);
  for (const auto& [id, g] : m.gaps) {
    if (!m.gap_props.count(g.pid)) throw InputError(g.where, "CGAP", id, fmt::format("PGAP {} is not defined", g.pid));
    const Grid& a = m.grid(g.ga, g.where, "CGAP", id);
    if (g.gb) {
      const Grid& b = m.grid(g.gb, g.where, "CGAP", id);
      if (!g.cid && (a.x - b.x).norm() <= coincident)
        throw InputError(g.where, "CGAP", id,
                         fmt::format("GA {} and GB {} coincide: CID is required (its T1 is the gap axis)", g.ga, g.gb));
    }
    if (g.g0) m.grid(g.g0, g.where, "CGAP", id);
    if (g.cid) {
      auto cs = m.coords.find(*g.cid);
      if (cs == m.coords.end()) throw InputError(g.where, "CGAP", id, fmt::format("CID {} is not defined", *g.cid));
    }
  }
  for (const auto& c : m.initial_conditions) m.grid(c.grid, c.where, "TIC", c.sid);
  for (const auto& d : m.dareas) m.grid(d.grid, d.where, "DAREA", d.sid);
  for (const auto& [sid, t] : m.tloads) {
    if (t.form == TransientLoadCard::Form::Table && !m.dynamic_tables.count(t.tid))
      throw InputError(t.where, t.card(), sid, fmt::format("TABLED1 {} is not defined", t.tid));
    bool darea = std::any_of(m.dareas.begin(), m.dareas.end(), [&](const DareaEntry& d) { return d.sid == t.excite; });
    if (!darea && !static_load_set(m, t.excite))
      throw InputError(t.where, t.card(), sid,
                       fmt::format("EXCITEID {} has no DAREA, FORCE, MOMENT, GRAV or LOAD entries", t.excite));
    if (m.dloads.count(sid))
      throw InputError(t.where, t.card(), sid,
                       fmt::format("SID {} is also a DLOAD id (DLOAD and TLOAD ids must differ)", sid));
  }
  for (const auto& [sid, d] : m.dloads)
    for (const auto& [s, l] : d.terms)
      if (!m.tloads.count(l))
        throw InputError(d.where, "DLOAD", sid, fmt::format("load set {} is not a TLOAD1 or TLOAD2", l));
}

}  // namespace flexrom::core
