#pragma once
// Bulk data of transient response (SOL 109 linear, SOL 129 with gaps), as read from a deck
// (core/src/deck/bdf_reader_dynamics.cpp). Formats follow the MSC Nastran Quick Reference Guide;
// what flexrom does with them is METHODS.md §6–7 (core/src/transient/).
//
//   CGAP    EID PID GA GB X1 X2 X3 CID      (or G0 in field 6); gap element between GA and GB
//   PGAP    PID U0 F0 KA KB KT MU1 MU2 / TMAX MAR TRMIN
//   TIC     SID G C U0 V0                   initial displacement and velocity (case control IC)
//   DAREA   SID P1 C1 A1 P2 C2 A2           spatial distribution of a dynamic load
//   DLOAD   SID S S1 L1 S2 L2 ...           combination of TLOAD1/TLOAD2 sets (case control DLOAD)
//   TLOAD1  SID EXCITEID DELAY TYPE TID US0 VS0          P(t) = A F(t − τ), F from TABLED1
//   TLOAD2  SID EXCITEID DELAY TYPE T1 T2 F P / C B      P(t) = A t̃^B e^(C t̃) cos(2πF t̃ + P°)
//   TABLED1 TID XAXIS YAXIS EXTRAP / x1 y1 x2 y2 ... ENDT
//   TSTEPNL ID NDT DT NO METHOD KSTEP MAXITER CONV / EPSU EPSP EPSW MAXDIV MAXQN MAXLS FSTRESS / MAXBIS ...
//   TSTEP   SID N1 DT1 NO1 / N2 DT2 NO2 ...  (case control TSTEP; SOL 109)
#include <Eigen/Dense>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "flexrom/core/errors.h"

namespace flexrom::core {

struct GapCard {  // CGAP
  int id = 0, pid = 0, ga = 0, gb = 0;   // gb = 0: grounded (CID required)
  std::optional<Eigen::Vector3d> v;     // orientation vector (element y) in GA's displacement system
  int g0 = 0;                            // or an orientation grid
  std::optional<int> cid;                // element system: its T1 is the gap axis
  SourceLocation where;
};

struct GapProperty {  // PGAP
  int id = 0;
  double u0 = 0;     // initial opening (closed when (u_A − u_B)·x ≥ U0)
  double f0 = 0;     // preload
  double ka = 0;     // closed axial stiffness (> 0)
  double kb = 0;     // open axial stiffness (blank: 1e-14 KA, as MSC Nastran)
  double tmax = 0, mar = 100, trmin = 0.001;  // penalty adjustment (read; the law is solved exactly)
  SourceLocation where;
};

struct InitialCondition {  // TIC
  int sid = 0, grid = 0, component = 0;  // component 1..6 (0 for a scalar point)
  double u0 = 0, v0 = 0;
  SourceLocation where;
};

struct DareaEntry {  // one (P, C, A) triple of a DAREA card
  int sid = 0, grid = 0, component = 0;
  double scale = 0;
  SourceLocation where;
};

struct DynamicLoadCombination {  // DLOAD
  int sid = 0;
  double scale = 1;
  std::vector<std::pair<double, int>> terms;  // (Si, Li)
  SourceLocation where;
};

struct TransientLoadCard {  // TLOAD1 and TLOAD2
  enum class Form { Table, Analytic };
  int sid = 0, excite = 0;
  Form form = Form::Table;
  double delay = 0;    // τ
  int tid = 0;         // TLOAD1: TABLED1 id
  double t1 = 0, t2 = 0, frequency = 0, phase_deg = 0, c = 0, b = 0;  // TLOAD2
  const char* card() const { return form == Form::Table ? "TLOAD1" : "TLOAD2"; }
  SourceLocation where;
};

struct DynamicTable {  // TABLED1
  int id = 0;
  bool log_x = false, log_y = false;
  bool flat = false;  // EXTRAP = 1: constant beyond the end points (default: linear extrapolation)
  std::vector<double> x, y;
  SourceLocation where;
  // Nastran's TABLED1 look-up: linear (or log) interpolation inside, linear extrapolation from the
  // two end points outside (or the end value with EXTRAP = 1); at a discontinuity (two equal x)
  // the mean of the two values.
  double operator()(double t) const;
};

struct TimeStepControl {  // TSTEPNL (SOL 129) and TSTEP (SOL 109)
  struct Segment {
    long steps = 0;  // N
    double dt = 0;   // DT
    long every = 1;  // NO: output every NO-th step
  };
  int id = 0;
  bool nonlinear = false;  // TSTEPNL
  std::vector<Segment> segments;
  std::string method = "ADAPT";  // TSTEPNL METHOD (flexrom keeps DT and cuts the step at gap events)
  int max_iterations = 10;        // TSTEPNL MAXITER
  double epsu = 1e-2, epsp = 1e-3, epsw = 1e-6;  // TSTEPNL convergence tolerances (read)
  int max_bisections = 5;         // TSTEPNL MAXBIS
  SourceLocation where;
  double duration() const;
};

}  // namespace flexrom::core
