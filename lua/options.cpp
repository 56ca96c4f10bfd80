#include "options.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "luax.hpp"

namespace slurry::lua {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// Option builders, so a declaration reads as one line per key.
Option number(std::string key, std::string unit, std::string def, std::optional<double> fallback, double lo,
              double hi, std::string description, bool lo_open = false) {
  Option o;
  o.key = std::move(key);
  o.type = "number";
  o.unit = std::move(unit);
  o.default_text = std::move(def);
  o.fallback = fallback;
  o.lo = lo;
  o.hi = hi;
  o.lo_open = lo_open;
  o.description = std::move(description);
  return o;
}
// > 0
Option positive(std::string key, std::string unit, std::string def, std::optional<double> fallback,
                std::string description) {
  return number(std::move(key), std::move(unit), std::move(def), fallback, 0, inf, std::move(description), true);
}
Option integer(std::string key, std::string def, std::optional<double> fallback, double lo, double hi,
               std::string description) {
  Option o = number(std::move(key), "", std::move(def), fallback, lo, hi, std::move(description));
  o.type = "integer";
  return o;
}
Option choice(std::string key, std::string def, std::vector<std::string> choices, std::string description) {
  Option o;
  o.key = std::move(key);
  o.type = "string";
  o.default_text = std::move(def);
  o.choices = std::move(choices);
  o.description = std::move(description);
  return o;
}
Option other(std::string key, std::string type, std::string unit, std::string def, std::string description) {
  Option o;
  o.key = std::move(key);
  o.type = std::move(type);
  o.unit = std::move(unit);
  o.default_text = std::move(def);
  o.description = std::move(description);
  return o;
}
Option positive_list(std::string key, std::string type, std::string unit, std::string def, std::string description) {
  Option o = positive(std::move(key), std::move(unit), std::move(def), std::nullopt, std::move(description));
  o.type = std::move(type);
  return o;
}
}  // namespace

std::string Option::bounds_text() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on the chained operator+.
    std::string s = lo_open ? "(" : "[";
    s += num(lo);
    s += ", ";
    s += num(hi);
    s += hi_open ? ")" : "]";
    return s;
  }
  if (has_lo) return (lo_open ? "> " : ">= ") + num(lo);
  if (has_hi) return (hi_open ? "< " : "<= ") + num(hi);
  return "";
}

std::vector<std::string> OptionTable::keys() const {
  std::vector<std::string> k;
  for (const auto& o : options) k.push_back(o.key);
  return k;
}

const Option& OptionTable::get(std::string_view key) const {
  for (const auto& o : options)
    if (o.key == key) return o;
  throw std::logic_error("option '" + std::string(key) + "' is not declared in " + name);
}

// ---- The declarations ----

const OptionTable& scene_options() {
  static const OptionTable t{
      "scene",
      "slurry.scene{...}",
      {
          [] {
            Option o = integer("dim", "2", 2, 2, 3, "dimension");
            o.choices = {"2", "3"};
            return o;
          }(),
          positive_list("box", "list of dim numbers", "m", "", "cell edges (Lx, Ly[, Lz]), whole multiples of dx"),
          positive("dx", "m", "", std::nullopt, "lattice spacing of the particles"),
          positive("h", "m", "dx", std::nullopt, "smoothing length; h/dx must lie in [0.5, 3]"),
          choice("kernel", "cubic_spline", {"cubic_spline", "wendland_c2"}, "smoothing kernel (support 2h)"),
          other("fluid", "table", "", "", "the fluid: the table scene.fluid below"),
          choice("viscosity_model", "stabilised", {"stabilised", "stress_tensor", "central", "morris"},
                 "viscous operator (README, core/include/slurry/scene.hpp)"),
          choice("pressure_gradient", "symmetric", {"symmetric", "renormalised"},
                 "pressure term of eq. (1): symmetric, the paper's; renormalised: p M^-1 like the viscous stress, "
                 "so the particles' arrangement turns no pressure into shear stress (needs viscosity_model "
                 "stabilised or stress_tensor; either integrator; core/include/slurry/scene.hpp)"),
          number("stabilisation", "", "1", 1.0, 0, 10,
                 "stabilised model only: strength of the damping of the part of v_ij the gradient does not explain; "
                 "it sets the short-wave dissipation (a shear wave's is exact at 2.0 along a lattice axis, "
                 "1.2 along the diagonal in 2D; test_operators)"),
          number("shear_rate", "1/s", "0", 0.0, -inf, inf,
                 "Lees-Edwards simple shear u = rate (y - Ly/2) e_x; 0: periodic cell"),
          other("initial_velocity", "\"shear\", \"rest\" or function(x, y[, z]) -> vx, vy[, vz]", "m/s",
                "\"shear\" with a shear_rate, else \"rest\"", "the particles' velocity at the start"),
          number("dt_safety", "", "0.9", 0.9, 1e-6, 1, "dt = dt_safety * min(acoustic, viscous, force limits)"),
          number("jitter", "dx", "0", 0.0, 0, 0.5, "random displacement of the lattice particles, fraction of dx"),
          integer("seed", "1", 1, -inf, inf, "random seed of the jitter"),
          number("shifting", "", "0.5", 0.5, 0, 10, "fluid particle shifting strength A (Lind et al. 2012); 0: off"),
          choice("shifting_near_bodies", "full", {"full", "tangential", "none"},
                 "the shift of a fluid particle within a body member's support: full, tangential (its component "
                 "along the body's surface normal, sum over members of V_j grad W, removed; docs/bodies.md), or none"),
          choice("shifting_away_from_bodies", "full", {"full", "none"},
                 "the shift of the other fluid particles (all of them in a scene without bodies): full, or none "
                 "(with bodies: only the fluid next to them shifts; docs/bodies.md)"),
          choice("integrator", "explicit", {"explicit", "imex"},
                 "time integrator: explicit kick-drift-kick, or imex (explicit pressure, implicit viscosity: dt free "
                 "of the viscous limit; docs/integrators.md)"),
          number("implicit_tolerance", "v_ref", "1e-8", 1e-8, 1e-14, 0.1,
                 "imex: the viscous solve stops when its largest residual, in velocity units, is below this times v_ref"),
          integer("implicit_max_iterations", "2000", 2000, 1, 1e7,
                  "imex: BiCGSTAB iterations per step before the run stops with a diagnosis"),
          number("implicit_acoustic_factor", "", "10", 10.0, 1e-3, 1e4,
                 "imex: dt may exceed the acoustic limit by this factor (capped by the advective limit 0.25 h / v_adv and the force limit)"),
          choice("implicit_preconditioner", "auto", {"auto", "diagonal", "laplacian"},
                 "imex: preconditioner of the solve; laplacian: an incomplete Cholesky factorisation of the "
                 "nearest-neighbour viscous Laplacian; auto: laplacian (docs/integrators.md)"),
          integer("implicit_preconditioner_blocks", "2", 2, 1, 1024,
                  "imex, laplacian: the cell's slabs whose triangular solves run side by side (one thread each; "
                  "fewer where a slab would be thin; the result depends on this, not on the threads)"),
          choice("implicit_advective_speed", "imposed", {"imposed", "peculiar"},
                 "imex: the speed v_adv of the advective limit 0.25 h / v_adv; imposed: v_ref, the largest imposed "
                 "speed; peculiar: the largest speed relative to the imposed shear flow + rate 2h, recomputed every "
                 "step (docs/integrators.md)"),
          number("implicit_force_displacement", "h", "0.0625", 1.0 / 16.0, 1e-6, 1,
                 "imex: the force limit sqrt(k h / a_max) caps the corrector's move dt^2 a at k h (0.0625: the "
                 "explicit step's 0.25 sqrt(h / a_max); docs/integrators.md)"),
          integer("renumber_every", "20", 20, 0, 1e9,
                  "steps between renumberings of the particles in cell order (memory locality; round-off only); "
                  "0: never"),
          number("neighbour_skin", "support", "0.05", 0.05, 0, 1,
                 "explicit integrator: the neighbour search lists candidates within the kernel support plus this "
                 "skin and runs again only once a pair could have closed it; in between, each step recomputes the "
                 "candidates' pair data (round-off only; capped where the cell is small); 0: a search every step"),
          number("contact_range", "m", "0", 0.0, 0, inf,
                 "contact repulsion between disks / spheres: the surface gap below which a central force "
                 "contact_force (1 - gap / contact_range) pushes a pair apart; 0: off (explicit integrator; other "
                 "shapes refused; core/include/slurry/scene.hpp)"),
          number("contact_force", "N", "0", 0.0, 0, inf, "the contact repulsion's force at zero gap (needs contact_range)"),
      },
      "`fluid` is required. `initial_velocity = \"shear\"` needs a non-zero `shear_rate`; `stabilisation` only "
      "with `viscosity_model = \"stabilised\"`; `implicit_tolerance`, `implicit_max_iterations`, "
      "`implicit_acoustic_factor`, `implicit_preconditioner`, `implicit_preconditioner_blocks`, "
      "`implicit_advective_speed` and `implicit_force_displacement` only with `integrator = \"imex\"`."};
  return t;
}

const OptionTable& fluid_options() {
  static const OptionTable t{
      "scene.fluid",
      "slurry.scene{ fluid = {...} }",
      {
          number("viscosity", "Pa s", "", std::nullopt, 0, inf, "dynamic viscosity eta"),
          positive("density", "kg/m^3", "1000", 1000.0, "rest density rho0"),
          positive("sound_speed", "m/s", "nil (automatic: max(10 v_ref, sqrt(1e3 eta rate / rho)))", std::nullopt,
                   "artificial speed of sound c0"),
          number("background_pressure", "Pa", "0", 0.0, 0, inf, "background pressure p_b"),
          choice("eos", "linear", {"linear", "tait"}, "equation of state"),
          number("tait_gamma", "", "7", 7.0, 1, 10, "exponent of the Tait equation"),
      },
      ""};
  return t;
}

const OptionTable& run_options() {
  static const OptionTable t{
      "run",
      "sim:run{...}",
      {
          number("t_end", "s", "", std::nullopt, -inf, inf, "end time (absolute), after the scene's time"),
          positive("dt", "s", "nil (automatic)", std::nullopt, "fixed time step; above the stable limit: a warning"),
          number("sample_every", "s", "0", 0.0, 0, inf, "on_sample interval of simulated time; 0: never"),
          other("on_sample", "function(scene)", "", "nil", "called at the start and every sample_every"),
          positive("max_steps", "", "1e9", 1e9, "a run estimated to need more steps stops before it starts"),
          other("snapshots", "table", "", "nil", "ParaView snapshots: the table run.snapshots below"),
          other("checkpoint", "table", "", "nil", "checkpoints: the table run.checkpoint below"),
      },
      "`on_sample` needs `sample_every > 0`."};
  return t;
}

const OptionTable& snapshot_options() {
  static const OptionTable t{
      "run.snapshots",
      "sim:run{ snapshots = {...} }",
      {
          positive("every", "s", "", std::nullopt, "simulated time between snapshots"),
          [] {
            Option o = other("fields", "list of strings", "",
                             "velocity, density, pressure (+ body_id with bodies, particle_id when renumbering)",
                             "point arrays written");
            o.choices = {"position", "velocity", "density", "pressure", "body_id", "shear_rate", "particle_id"};
            return o;
          }(),
          other("path", "string", "", "\"snapshots/\"", "a folder (ending in /) or a file prefix in the output folder"),
      },
      ""};
  return t;
}

const OptionTable& checkpoint_options() {
  static const OptionTable t{
      "run.checkpoint",
      "sim:run{ checkpoint = {...} }",
      {
          integer("every_steps", "nil", std::nullopt, 1, inf, "steps between checkpoints"),
          positive("every_seconds", "s", "nil", std::nullopt, "wall-clock time between checkpoints"),
          other("path", "string", "", "\"checkpoint.slcp\"", "the checkpoint file in the output folder"),
      },
      "At least one of `every_steps` and `every_seconds`."};
  return t;
}

const OptionTable& add_body_options() {
  static const OptionTable t{"add_body options",
                             "sim:add_body(shape, {...})",
                             {positive("density", "kg/m^3", "the fluid's (neutrally buoyant)", std::nullopt,
                                       "the body's density")},
                             ""};
  return t;
}

const OptionTable& sample_grid_options() {
  static const OptionTable t{
      "sample_grid",
      "sim:sample_grid{...}",
      {
          integer("n", "Lx/dx + 1, ... (a point per particle spacing, both faces)", std::nullopt, 1, 1e5,
                  "points per axis; 1 only where lo = hi (a plane)"),
          other("lo", "list of dim numbers", "m", "0, 0[, 0]", "first grid point; may lie outside the cell"),
          other("hi", "list of dim numbers", "m", "Lx, Ly[, Lz]", "last grid point; above lo or equal (n = 1)"),
          [] {
            Option o = other("fields", "list of strings", "", "all available (shear_rate: stabilised model only)",
                             "fields sampled");
            o.choices = {"velocity", "shear_rate", "density", "pressure"};
            return o;
          }(),
          choice("weights", "linear", {"linear", "shepard"},
                 "linear: first-moment corrected (exact for linear fields); shepard: sum V f W / sum V W"),
      },
      "`n` is a list of dim integers. At most 5e7 points."};
  return t;
}

const OptionTable& write_csv_options() {
  static const OptionTable t{"write_csv options",
                             "grid:write_csv(path, {...})",
                             {integer("digits", "17", 17, 3, 17, "significant digits (17: exact round trip)")},
                             ""};
  return t;
}

const OptionTable& round_shape_options(int dim) {
  static const OptionTable disk{"slurry.shape.disk",
                                "slurry.shape.disk{...}",
                                {positive("d", "m", "", std::nullopt, "diameter"),
                                 other("center", "list of 2 numbers", "m", "", "centre")},
                                ""};
  static const OptionTable sphere{"slurry.shape.sphere",
                                  "slurry.shape.sphere{...}",
                                  {positive("d", "m", "", std::nullopt, "diameter"),
                                   other("center", "list of 3 numbers", "m", "", "centre")},
                                  ""};
  return dim == 2 ? disk : sphere;
}

const OptionTable& oriented_shape_options(int dim, bool box) {
  auto make = [](int d, bool b) {
    const std::string name = b ? (d == 2 ? "rectangle" : "box") : (d == 2 ? "ellipse" : "ellipsoid");
    const std::string list = "list of " + std::to_string(d) + " numbers";
    OptionTable t{"slurry.shape." + name, "slurry.shape." + name + "{...}", {}, ""};
    t.options.push_back(positive_list(b ? "size" : "axes", list, "m", "",
                                      b ? "edge lengths along axis, second_axis[, the third]"
                                        : "full axis lengths along axis, second_axis[, the third]"));
    t.options.push_back(other("center", list, "m", "", "centre"));
    t.options.push_back(other("axis", list, "", d == 2 ? "1, 0" : "1, 0, 0", "direction of the first axis (any length)"));
    if (d == 3) {
      t.options.push_back(other("second_axis", list, "", "nil (any perpendicular)",
                                "direction of the second axis (made perpendicular to axis)"));
    }
    return t;
  };
  static const OptionTable ellipse = make(2, false), ellipsoid = make(3, false), rectangle = make(2, true),
                           cuboid = make(3, true);
  if (box) return dim == 2 ? rectangle : cuboid;
  return dim == 2 ? ellipse : ellipsoid;
}

const OptionTable& implicit_shape_options() {
  static const OptionTable t{
      "slurry.shape.implicit",
      "slurry.shape.implicit{...}",
      {other("inside", "function(x, y[, z]) -> boolean", "", "", "true inside the body"),
       other("bounds", "{ {xmin, ymin[, zmin]}, {xmax, ymax[, zmax]} }", "m", "", "a box holding the body")},
      ""};
  return t;
}

const OptionTable& random_placement_options() {
  static const OptionTable t{
      "random_placement",
      "slurry.random_placement{...}",
      {
          [] {
            Option o = integer("dim", "3", 3, 2, 3, "dimension");
            o.choices = {"2", "3"};
            return o;
          }(),
          positive_list("box", "list of dim numbers", "m", "", "cell edges"),
          choice("shape", "sphere (3D), disk (2D)", {"sphere", "spheroid", "disk", "ellipse"},
                 "3D: sphere or spheroid; 2D: disk or ellipse"),
          positive("d", "m", "", std::nullopt, "diameter (sphere, disk)"),
          positive_list("axes", "list of 2 numbers", "m", "", "full lengths along and across the axis (spheroid, ellipse)"),
          integer("n", "", std::nullopt, 1, 1e6, "number of bodies (or phi)"),
          number("phi", "", "", std::nullopt, 1e-9, 0.9, "target volume fraction (or n)"),
          choice("orientation", "random", {"random", "aligned"}, "uniform on the sphere (circle), or along axis"),
          other("axis", "list of dim numbers", "", "nil", "orientation = \"aligned\" only: the common axis"),
          number("min_gap", "m", "0", 0.0, 0, inf, "smallest surface-to-surface distance"),
          integer("seed", "1", 1, -inf, inf, "random seed"),
          integer("max_attempts", "200000", 200000, 1, inf, "attempts per body before giving up"),
      },
      "Exactly one of `n` and `phi`; `d` for round shapes, `axes` for the others."};
  return t;
}

// The reference module's tables (lua/bind_reference.cpp reads the values;
// its checks are the ones stated here).
const OptionTable& jeffery_orbit_options() {
  static const OptionTable t{
      "jeffery_orbit",
      "slurry.reference.jeffery_orbit{...}",
      {
          other("aspect", "number", "", "", "aspect ratio r = a/b, > 0 (required)"),
          other("shear_rate", "number", "1/s", "1", "shear rate"),
          other("p0", "list of 3 numbers", "", "", "initial axis (normalised; not zero; required)"),
          other("t_end", "number", "s", "", "end time (required)"),
          other("samples", "integer", "", "200", "output intervals, in [1, 1e7]"),
          other("rtol", "number", "", "1e-12", "CVODE relative tolerance"),
          other("atol", "number", "", "1e-14", "CVODE absolute tolerance"),
      },
      "Returns samples + 1 records {t, p, phi, projected, theta, C} (docs/reference.md)."};
  return t;
}

const OptionTable& jeffery_ensemble_options() {
  static const OptionTable t{
      "jeffery_ensemble",
      "slurry.reference.jeffery_ensemble{...}",
      {
          other("aspect", "number", "", "", "aspect ratio r = a/b, > 0 (required)"),
          other("n", "integer", "", "", "ensemble size, in [2, 1e8] (required unless p0 is given; must match it)"),
          other("strain", "number", "", "", "total strain rate t (required)"),
          other("seed", "integer", "", "1", "random seed of the initial axes, >= 0 (not with p0)"),
          other("samples", "integer", "", "0", "output intervals over the strain, in [0, 1e7]; 0: 10 per unit strain"),
          other("rtol", "number", "", "1e-7", "CVODE relative tolerance"),
          other("atol", "number", "", "1e-9", "CVODE absolute tolerance"),
          other("window", "list of 2 numbers", "", "the whole run",
                "averaging window {strain_start, strain_end}, 0 <= start < end <= strain"),
          other("series", "boolean", "", "false", "also return the ensemble means at every output"),
          other("p0", "list of {x, y, z}", "", "nil", "explicit initial axes (instead of n and seed)"),
          other("batch", "integer", "", "64", "orbits integrated together, in [1, 4096]"),
      },
      "Returns mean_angle_deg, stderr_deg, tensor, ... (docs/reference.md)."};
  return t;
}

const OptionTable& random_orientations_options() {
  static const OptionTable t{
      "random_orientations",
      "slurry.reference.random_orientations{...}",
      {
          other("n", "integer", "", "", "number of axes, in [1, 1e8] (required)"),
          other("seed", "integer", "", "1", "random seed, >= 0"),
      },
      "The axes jeffery_ensemble{n =, seed =} starts from, uniform on the sphere."};
  return t;
}

const OptionTable& param_options() {
  static const OptionTable t{
      "param options",
      "param(name, default, help, {...})",
      {
          other("min", "number", "", "nil", "smallest accepted value (number parameters)"),
          other("max", "number", "", "nil", "largest accepted value (number parameters)"),
          other("above", "number", "", "nil", "the value must exceed this (number parameters; above = 0: positive)"),
          other("choices", "list", "", "nil", "the accepted values"),
      },
      "A parameter's type is its default's (number, integer, string, boolean); an override that does not parse, "
      "is out of range or not among the choices is an error naming it."};
  return t;
}

std::vector<const OptionTable*> all_option_tables() {
  return {&scene_options(),
          &fluid_options(),
          &run_options(),
          &snapshot_options(),
          &checkpoint_options(),
          &add_body_options(),
          &round_shape_options(2),
          &round_shape_options(3),
          &oriented_shape_options(2, false),
          &oriented_shape_options(3, false),
          &oriented_shape_options(2, true),
          &oriented_shape_options(3, true),
          &implicit_shape_options(),
          &random_placement_options(),
          &sample_grid_options(),
          &write_csv_options(),
          &jeffery_orbit_options(),
          &jeffery_ensemble_options(),
          &random_orientations_options(),
          &param_options()};
}

std::string options_markdown() {
  auto cell = [](std::string s) {
    std::string out;
    for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::string md =
      "# Option tables\n\n"
      "Generated by `slurry --options-doc > docs/options.md` from the declarations in\n"
      "`lua/options.cpp`, which the validation uses too; the CI test `options_doc` fails when this file\n"
      "differs from what the code declares. Do not edit by hand.\n\n"
      "Every table is checked strictly: an unknown key is an error naming the closest valid one, a wrong\n"
      "type or an out-of-range value an error naming the option, at the script line that made the call.\n"
      "Default empty: required. Bounds are inclusive unless written `>` or `(`.\n";
  for (const OptionTable* t : all_option_tables()) {
    md += "\n## " + t->name + "\n\n`" + t->call + "`\n\n";
    md += "| key | type | unit | default | bounds / choices | description |\n|---|---|---|---|---|---|\n";
    for (const auto& o : t->options) {
      std::string range = o.bounds_text();
      if (!o.choices.empty()) {
        range.clear();
        for (const auto& c : o.choices) range += (range.empty() ? "" : ", ") + ("`" + c + "`");
      }
      md += "| `" + o.key + "` | " + cell(o.type) + " | " + cell(o.unit) + " | " + cell(o.default_text) + " | " +
            cell(range) + " | " + cell(o.description) + " |\n";
    }
    if (!t->note.empty()) md += "\n" + t->note + "\n";
  }
  return md;
}

// ---- Validation ----

void check_keys(lua_State* L, int index, const OptionTable& table) { check_keys(L, index, table.name, table.keys()); }

void check_bounds(double v, const Option& o, const std::string& name) {
  const bool below = o.lo_open ? !(v > o.lo) : !(v >= o.lo);
  const bool above = o.hi_open ? !(v < o.hi) : !(v <= o.hi);
  if (!below && !above) return;
  if (!o.choices.empty() && o.type == "integer") {
    std::string list;
    for (size_t k = 0; k < o.choices.size(); ++k) {
      list += (k == 0 ? "" : k + 1 == o.choices.size() ? " or " : ", ") + o.choices[k];
    }
    throw ScriptError(name + " must be " + list + ", got " + num(v));
  }
  const bool has_lo = std::isfinite(o.lo), has_hi = std::isfinite(o.hi);
  if (has_lo && has_hi) throw ScriptError(name + " must lie in " + o.bounds_text() + ", got " + num(v));
  throw ScriptError(name + " must be " + o.bounds_text() + ", got " + num(v));
}

double opt_number(lua_State* L, int index, const OptionTable& table, const char* key, std::optional<double> fallback) {
  const Option& o = table.get(key);
  const double v = get_number(L, index, key, table.name, fallback ? fallback : o.fallback);
  check_bounds(v, o, table.name + "." + key);
  return v;
}

long long opt_integer(lua_State* L, int index, const OptionTable& table, const char* key,
                      std::optional<long long> fallback) {
  const Option& o = table.get(key);
  std::optional<long long> def = fallback;
  if (!def && o.fallback) def = static_cast<long long>(*o.fallback);
  const long long v = get_integer(L, index, key, table.name, def);
  check_bounds(static_cast<double>(v), o, table.name + "." + key);
  return v;
}

std::string opt_choice(lua_State* L, int index, const OptionTable& table, const char* key) {
  const Option& o = table.get(key);
  std::optional<std::string> def;
  if (!o.default_text.empty() && o.default_text != "nil") def = o.default_text;
  return get_enum(L, index, key, table.name, o.choices, def);
}

}  // namespace slurry::lua
