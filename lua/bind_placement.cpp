// slurry.random_placement{...}: random non-overlapping spheres, spheroids,
// disks or ellipses in a periodic cell (core/include/slurry/placement.hpp).
#include <cmath>

#include "luax.hpp"
#include "options.hpp"
#include "slurry/placement.hpp"
#include "study.hpp"

namespace slurry::lua {

namespace {

template <int D>
int place(lua_State* L, const std::string& shape) {
  // Options as declared in random_placement_options() (lua/options.cpp, docs/options.md).
  const OptionTable& opt = random_placement_options();
  PlacementOptions<D> o;
  const std::string what = opt.name;
  auto box = get_number_array(L, 1, "box", what, D);
  for (int k = 0; k < D; ++k) {
    check_bounds(box[k], opt.get("box"), what + ".box[" + std::to_string(k + 1) + "]");
    o.box[k] = box[k];
  }
  const bool round = shape == "sphere" || shape == "disk";
  if (round) {
    if (has_field(L, 1, "axes")) throw ScriptError(what + ": a " + shape + " takes d, not axes");
    o.major = o.minor = opt_number(L, 1, opt, "d");
  } else {
    if (has_field(L, 1, "d")) throw ScriptError(what + ": a " + shape + " takes axes = {major, minor}, not d");
    auto axes = get_number_array(L, 1, "axes", what, 2);
    check_bounds(axes[0], opt.get("axes"), what + ".axes[1]");
    check_bounds(axes[1], opt.get("axes"), what + ".axes[2]");
    o.major = axes[0];
    o.minor = axes[1];
  }
  const double vbody = body_volume<D>(o.major, o.minor);
  const bool has_n = has_field(L, 1, "n"), has_phi = has_field(L, 1, "phi");
  if (has_n == has_phi) throw ScriptError(what + ": give exactly one of n (number of bodies) and phi (volume fraction)");
  if (has_n) {
    const long long n = opt_integer(L, 1, opt, "n");
    o.n = static_cast<int>(n);
  } else {
    const double phi = opt_number(L, 1, opt, "phi");
    o.n = std::max(1, static_cast<int>(std::lround(phi * o.box.prod() / vbody)));
  }
  const std::string orientation = opt_choice(L, 1, opt, "orientation");
  const bool random = orientation == "random";
  // A sphere or disk keeps the common axis (its orientation has no meaning);
  // a spheroid or ellipse with equal axes gets random axes like any other, so
  // that a sphere's tracked axis samples the sphere (aspect 1 of issue 8).
  o.random_orientation = random && !round;
  if (has_field(L, 1, "axis")) {
    if (random) throw ScriptError(what + ".axis needs orientation = \"aligned\"");
    auto ax = get_number_array(L, 1, "axis", what, D);
    for (int k = 0; k < D; ++k) o.axis[k] = ax[k];
    if (o.axis.norm() == 0) throw ScriptError(what + ".axis must not be zero");
  }
  o.min_gap = opt_number(L, 1, opt, "min_gap");
  o.seed = static_cast<unsigned long>(opt_integer(L, 1, opt, "seed"));
  o.max_attempts = static_cast<long>(opt_integer(L, 1, opt, "max_attempts"));
  std::vector<PlacedBody<D>> bodies;
  try {
    bodies = place_random<D>(o);
  } catch (const std::exception& e) {
    throw ScriptError(e.what());
  }
  lua_createtable(L, 0, 4);
  lua_createtable(L, static_cast<int>(bodies.size()), 0);
  for (size_t i = 0; i < bodies.size(); ++i) {
    lua_createtable(L, 0, 2);
    push_vector(L, bodies[i].center.data(), D);
    lua_setfield(L, -2, "center");
    push_vector(L, bodies[i].axis.data(), D);
    lua_setfield(L, -2, "axis");
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  lua_setfield(L, -2, "bodies");
  lua_pushinteger(L, static_cast<lua_Integer>(bodies.size()));
  lua_setfield(L, -2, "n");
  lua_pushnumber(L, bodies.size() * vbody / o.box.prod());
  lua_setfield(L, -2, "phi");
  lua_pushnumber(L, vbody);
  lua_setfield(L, -2, "body_volume");
  return 1;
}

// random_placement{ dim =, box =, shape = "sphere"|"spheroid"|"disk"|"ellipse",
//                   d = (sphere, disk) | axes = {major, minor} (full lengths),
//                   n = | phi =, orientation = "random"|"aligned", axis =,
//                   min_gap = 0, seed = 1, max_attempts = 200000 }
int random_placement(lua_State* L) {
  study_of(L).enter_compute(L);
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_settop(L, 1);
  check_keys(L, 1, random_placement_options());
  const long long dim = opt_integer(L, 1, random_placement_options(), "dim");
  const std::string shape = get_enum(L, 1, "shape", "random_placement",
                                     dim == 3 ? std::vector<std::string>{"sphere", "spheroid"}
                                              : std::vector<std::string>{"disk", "ellipse"},
                                     dim == 3 ? "sphere" : "disk");
  return dim == 2 ? place<2>(L, shape) : place<3>(L, shape);
}

}  // namespace

void open_placement_api(lua_State* L) {
  lua_pushcfunction(L, protect<random_placement>);
  lua_setfield(L, -2, "random_placement");
}

}  // namespace slurry::lua
