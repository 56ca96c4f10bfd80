// Declared option tables (issue 9): each Lua option table (scene{...},
// scene.fluid, run{...}, ...) is declared once, key by key, with its type,
// unit, default, bounds or choices and a one-line description. The binding
// code validates through the declaration (unknown keys, types, bounds) and
// `slurry --options-doc` prints every declaration as docs/options.md, which
// a CI test compares with the committed file: the reference cannot drift
// from what the code accepts.
#pragma once

#include <lua.hpp>

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace slurry::lua {

struct Option {
  std::string key;
  std::string type;         // as the docs show it: "number", "integer", "string", "list of D numbers", ...
  std::string unit;         // "m", "Pa s", "1/s", "" (dimensionless or not a quantity)
  std::string default_text; // as the docs show it; "" = required, "nil" = absent means off / automatic
  std::optional<double> fallback;  // the numeric default the validation uses (when one number)
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  std::vector<std::string> choices;  // strings (or integers, for dim) the option takes
  std::string description;
  std::string bounds_text() const;  // "> 0", "[0, 10]", "" for unbounded
};

struct OptionTable {
  std::string name;  // as error messages name it: "scene.fluid"
  std::string call;  // where it is given: "slurry.scene{ fluid = {...} }"
  std::vector<Option> options;
  std::string note;  // constraints between options, for the docs
  std::vector<std::string> keys() const;
  const Option& get(std::string_view key) const;  // std::logic_error for an undeclared key
};

// The declarations (options.cpp), in the order docs/options.md lists them.
const OptionTable& scene_options();
const OptionTable& fluid_options();
const OptionTable& run_options();
const OptionTable& snapshot_options();
const OptionTable& checkpoint_options();
const OptionTable& add_body_options();
const OptionTable& sample_grid_options();
const OptionTable& write_csv_options();
const OptionTable& round_shape_options(int dim);      // disk (2), sphere (3)
const OptionTable& oriented_shape_options(int dim, bool box);  // ellipse, ellipsoid, rectangle, box
const OptionTable& implicit_shape_options();
const OptionTable& random_placement_options();
const OptionTable& jeffery_orbit_options();
const OptionTable& jeffery_ensemble_options();
const OptionTable& random_orientations_options();
const OptionTable& param_options();
std::vector<const OptionTable*> all_option_tables();

// docs/options.md: every table as a markdown table.
std::string options_markdown();

// Validation through a declaration: an unknown key names the closest valid one.
void check_keys(lua_State* L, int index, const OptionTable& table);
// A number/integer option: type checked, the declared default when absent
// (or `fallback` when given: a default that depends on other options), the
// declared bounds enforced ("scene.dx must be > 0, got -1"). Absent without
// any default: "scene.dx is required".
double opt_number(lua_State* L, int index, const OptionTable& table, const char* key,
                  std::optional<double> fallback = std::nullopt);
long long opt_integer(lua_State* L, int index, const OptionTable& table, const char* key,
                      std::optional<long long> fallback = std::nullopt);
// A string option restricted to the declared choices (default: the declared one).
std::string opt_choice(lua_State* L, int index, const OptionTable& table, const char* key);
// The declared bounds applied to a value obtained otherwise (an array element: name it in `name`).
void check_bounds(double value, const Option& option, const std::string& name);

}  // namespace slurry::lua
