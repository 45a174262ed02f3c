#pragma once
// core::Model: what a deck (or code) defines: grids, coordinate systems, elements, properties,
// materials, constraints, load sets and parameters. It knows nothing about solving.
// Units are the model's own consistent set; nothing is converted.
#include <Eigen/Dense>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "flexrom/core/bdf_deck.h"
#include "flexrom/core/coordinates.h"
#include "flexrom/core/dynamic_cards.h"
#include "flexrom/core/errors.h"

namespace flexrom::core {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct Grid {
  int id = 0;
  int cp = 0;       // coordinate system of the input position
  Vec3 x_input{0, 0, 0};
  int cd = 0;       // displacement coordinate system (the DOFs are resolved in it)
  std::string ps;   // permanent single-point constraints
  Vec3 x{0, 0, 0};  // position in the basic system (resolved)
  SourceLocation where;
};

struct Material {  // MAT1
  int id = 0;
  double E = 0, G = 0, nu = 0, rho = 0;
  SourceLocation where;
};

// Cross-section properties at one station of a bar or beam (PBAR, PBARL, PBEAM, PBEAML).
// Element axes: x from end A to end B, plane 1 = x-y (I1 = Izz), plane 2 = x-z (I2 = Iyy).
struct BeamSection {
  double A = 0, I1 = 0, I2 = 0, I12 = 0, J = 0;
  double nsm = 0;          // non-structural mass per length
  double nsi = 0;          // non-structural mass moment of inertia per length (about the NSM cg)
  double cw = 0;           // warping coefficient (read; not used)
  double m1 = 0, m2 = 0;   // NSM centre of gravity, (y, z) from the shear centre
  double n1 = 0, n2 = 0;   // neutral axis, (y, z) from the shear centre
};

struct BeamProperty {
  enum class Kind { PBAR, PBARL, PBEAM, PBEAML };
  int id = 0;
  int mid = 0;
  Kind kind = Kind::PBAR;
  std::string section_type;          // PBARL/PBEAML: ROD, TUBE, BAR, ...
  BeamSection end_a, end_b;          // PBAR/PBARL: end_b == end_a
  // Intermediate PBEAM stations (x/xb in (0,1)) for properties that vary along the element.
  std::vector<std::pair<double, BeamSection>> stations;  // includes 0 and 1
  std::vector<std::pair<double, std::vector<double>>> dims;  // PBARL/PBEAML dims per station
  // Shear stiffness factors K1, K2 (shear area = K*A). 0 means rigid in shear (PBAR default).
  double k1 = 0, k2 = 0;
  SourceLocation where;
  bool tapered() const { return stations.size() > 2 || dims.size() > 1; }
  bool is_beam() const { return kind == Kind::PBEAM || kind == Kind::PBEAML; }
};

struct BeamElementCard {  // CBAR and CBEAM
  int id = 0, pid = 0, ga = 0, gb = 0;
  bool cbeam = false;
  std::optional<Vec3> v;  // orientation vector (X1, X2, X3) in GA's displacement system
  int g0 = 0;             // or orientation grid
  std::string offt = "GGG";
  std::string pa, pb;     // pin flags
  Vec3 wa{0, 0, 0}, wb{0, 0, 0};
  SourceLocation where;
};

struct RodProperty {  // PROD (or CONROD's own fields)
  int id = 0, mid = 0;
  double A = 0, J = 0, C = 0, nsm = 0;
  SourceLocation where;
};

struct RodElement {  // CROD, CONROD
  int id = 0, pid = 0, ga = 0, gb = 0;
  bool conrod = false;
  RodProperty own;  // CONROD
  SourceLocation where;
};

struct SpringProperty {  // PELAS
  int id = 0;
  double k = 0, ge = 0, s = 0;
  SourceLocation where;
};

struct SpringElement {  // CELAS1 (pid) and CELAS2 (k)
  int id = 0, pid = 0;
  double k = 0;  // CELAS2
  bool has_own_k = false;
  int g1 = 0, c1 = 0, g2 = 0, c2 = 0;  // g2 = 0: grounded
  SourceLocation where;
};

struct BushProperty {  // PBUSH (K line)
  int id = 0;
  double k[6] = {0, 0, 0, 0, 0, 0};
  double b[6] = {0, 0, 0, 0, 0, 0};
  double ge[6] = {0, 0, 0, 0, 0, 0};
  double m[6] = {0, 0, 0, 0, 0, 0};
  SourceLocation where;
};

struct BushElement {  // CBUSH
  int id = 0, pid = 0, ga = 0, gb = 0;  // gb = 0: grounded
  std::optional<Vec3> v;
  int g0 = 0;
  std::optional<int> cid;  // element system; -1 = use orientation (v/g0); blank = basic/GA rules
  double s = 0.5;          // spring location between GA and GB
  int ocid = -1;
  Vec3 s_offset{0, 0, 0};
  SourceLocation where;
};

struct ConcentratedMass {  // CONM2
  int id = 0, g = 0, cid = 0;
  double mass = 0;
  Vec3 offset{0, 0, 0};  // X1..X3, in cid (cid = -1: absolute basic position of the cg)
  Mat3 inertia = Mat3::Zero();  // about the cg, in cid
  SourceLocation where;
};

struct Rbe2 {
  int id = 0, gn = 0;
  std::string cm;
  std::vector<int> gm;
  SourceLocation where;
};

struct Rbe3 {
  struct Group {
    double weight = 1;
    std::string c;
    std::vector<int> grids;
  };
  int id = 0, refgrid = 0;
  std::string refc;
  std::vector<Group> groups;
  std::vector<std::pair<int, std::string>> um;  // UM grids/components (dependent set)
  SourceLocation where;
};

struct SpcEntry {  // one grid/component set of an SPC or SPC1 card
  int sid = 0, grid = 0;
  std::string components;
  double value = 0;  // enforced displacement (SPC only)
  SourceLocation where;
};

struct SpcAdd {
  int sid = 0;
  std::vector<int> sets;
  SourceLocation where;
};

struct NodalLoad {  // FORCE and MOMENT
  int sid = 0, grid = 0, cid = 0;
  double scale = 0;
  Vec3 n{0, 0, 0};
  bool moment = false;
  SourceLocation where;
};

struct GravLoad {
  int sid = 0, cid = 0;
  double scale = 0;
  Vec3 n{0, 0, 0};
  SourceLocation where;
};

struct LoadCombination {
  int sid = 0;
  double scale = 1;
  std::vector<std::pair<double, int>> terms;
  SourceLocation where;
};

struct EigrlCard {
  int sid = 0;
  std::optional<double> v1, v2;  // frequency range (Hz)
  int nd = 0;                    // number of roots wanted (0: all in range)
  std::string norm = "MASS";
  SourceLocation where;
};

// ---- Shells and solids (CQUAD4, CTRIA3, CQUAD8, CTRIA6, PSHELL, PCOMP, MAT2, MAT8, CHEXA, CPENTA,
// CTETRA, PSOLID). Formulations: shell_element.cpp, laminate.cpp, solid_element.cpp.

struct Mat2 {  // anisotropic plane-stress material: G11 G12 G13 G22 G23 G33 (symmetric 3x3)
  int id = 0;
  Mat3 G = Mat3::Zero();  // on (ε1, ε2, γ12)
  double rho = 0;
  SourceLocation where;
};

struct Mat8 {  // orthotropic plane-stress material (shell plies)
  int id = 0;
  double E1 = 0, E2 = 0, nu12 = 0, G12 = 0;
  double G1z = 0, G2z = 0;  // transverse shear moduli; 0 = blank (rigid in shear)
  double rho = 0;
  SourceLocation where;
};

struct ShellProperty {  // PSHELL
  int id = 0;
  int mid1 = 0, mid2 = 0, mid3 = 0, mid4 = 0;  // 0 = blank
  double t = 0;
  double bending_ratio = 1.0;      // 12I/T³
  double shear_ratio = 0.833333;   // TS/T
  double nsm = 0;                  // non-structural mass per area
  double z1 = 0, z2 = 0;           // fibre distances for stress (no effect on K, M)
  SourceLocation where;
};

struct Ply {
  int mid = 0;
  double t = 0;
  double theta = 0;  // degrees, from the element's material axis
};

struct CompositeProperty {  // PCOMP
  int id = 0;
  std::optional<double> z0;  // bottom surface from the reference plane; blank: −total/2
  double nsm = 0;
  std::string lam;           // "", "SYM", "MEM", "BEND"
  std::vector<Ply> plies;    // as given on the card (one half for SYM)
  std::vector<Ply> layup() const;  // every ply through the thickness, bottom to top
  double thickness() const;
  SourceLocation where;
};

struct ShellElement {  // CQUAD4, CTRIA3, CQUAD8, CTRIA6
  enum class Kind { CQUAD4, CTRIA3, CQUAD8, CTRIA6 };
  int id = 0, pid = 0;
  Kind kind = Kind::CQUAD4;
  std::vector<int> grids;  // corners, then mid-side nodes (all of them: none may be left out)
  double theta = 0;        // material angle (degrees) when mcid < 0
  int mcid = -1;           // material coordinate system (>= 0) instead of THETA
  double zoffs = 0;        // grid plane -> element reference plane, along the element normal
  int tflag = 0;           // 0: corner thicknesses are values; 1: fractions of PSHELL T
  std::vector<std::optional<double>> corner_t;  // T1..Tn (blank: PSHELL T)
  SourceLocation where;
  const char* card() const;
  int corners() const { return kind == Kind::CQUAD4 || kind == Kind::CQUAD8 ? 4 : 3; }
};

struct SolidProperty {  // PSOLID
  int id = 0, mid = 0;
  int cordm = 0;
  std::string integration;  // ISOP as given (read; the element uses its default rule)
  SourceLocation where;
};

struct SolidElement {  // CHEXA (8, 20), CPENTA (6), CTETRA (4, 10)
  enum class Kind { CHEXA, CPENTA, CTETRA };
  int id = 0, pid = 0;
  Kind kind = Kind::CHEXA;
  std::vector<int> grids;  // Nastran's order: corners, then mid-side nodes
  SourceLocation where;
  const char* card() const;
};

struct DofRef {
  int grid = 0;
  int component = 0;  // 1..6
  auto operator<=>(const DofRef&) const = default;
};

struct Model {
  std::string source;  // deck path
  ExecutiveControl executive;
  CaseControl case_control;

  std::map<int, Grid> grids;
  std::map<int, CoordSystem> coords;  // resolved, 0 = basic
  std::map<int, Material> materials;
  std::map<int, BeamProperty> beam_props;
  std::map<int, BeamElementCard> beams;
  std::map<int, RodProperty> rod_props;
  std::map<int, RodElement> rods;
  std::map<int, SpringProperty> spring_props;
  std::map<int, SpringElement> springs;
  std::map<int, BushProperty> bush_props;
  std::map<int, BushElement> bushes;
  std::map<int, ConcentratedMass> masses;
  std::map<int, Rbe2> rbe2s;
  std::map<int, Rbe3> rbe3s;
  std::vector<SpcEntry> spcs;
  std::map<int, SpcAdd> spcadds;
  std::vector<NodalLoad> nodal_loads;
  std::vector<GravLoad> gravs;
  std::map<int, LoadCombination> load_combinations;
  std::map<int, EigrlCard> eigrls;
  std::set<DofRef> aset, qset;
  std::map<int, std::vector<int>> set1;
  std::map<std::string, std::string> params;
  std::map<std::string, int> ignored_cards;  // cards without effect on flexrom's results
  std::map<int, Mat2> mat2s;
  std::map<int, Mat8> mat8s;
  std::map<int, ShellProperty> shell_props;
  std::map<int, CompositeProperty> composite_props;
  std::map<int, ShellElement> shells;
  std::map<int, SolidProperty> solid_props;
  std::map<int, SolidElement> solids;
  // Element quality (warp, skew, aspect ratio, Jacobian ratio) beyond the usual limits: one line
  // per metric and element type, filled on reading (element_quality.h).
  std::vector<std::string> quality_warnings;

  // PARAM helpers with Nastran's defaults.
  double param_real(const std::string& name, double fallback) const;
  int param_int(const std::string& name, int fallback) const;
  std::string param_str(const std::string& name, const std::string& fallback) const;
  double wtmass() const { return param_real("WTMASS", 1.0); }
  bool coupled_mass() const { return param_int("COUPMASS", -1) > 0; }
  // MSC's NASTRAN BARMASS: >= 1 includes the torsional inertia in the CBAR mass.
  int barmass() const;

  const Grid& grid(int id, const SourceLocation& where, const std::string& card, long card_id) const;

  // ASET, ASET1: the card that named each DOF of `aset` ("deck.bdf:47: ASET1"), for messages.
  std::map<DofRef, std::string> aset_card;

  // ---- Transient response: CGAP, PGAP, TIC, DAREA, DLOAD, TLOAD1, TLOAD2, TABLED1, TSTEPNL,
  // TSTEP (dynamic_cards.h, bdf_reader_dynamics.cpp; integrated by core/src/transient/).
  std::map<int, GapCard> gaps;
  std::map<int, GapProperty> gap_props;
  std::vector<InitialCondition> initial_conditions;
  std::vector<DareaEntry> dareas;
  std::map<int, DynamicLoadCombination> dloads;
  std::map<int, TransientLoadCard> tloads;
  std::map<int, DynamicTable> dynamic_tables;
  std::map<int, TimeStepControl> time_steps, nonlinear_time_steps;  // TSTEP, TSTEPNL
};

}  // namespace flexrom::core
