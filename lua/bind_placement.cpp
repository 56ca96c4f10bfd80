// slurry.random_placement{...}: random non-overlapping spheres, spheroids,
// disks or ellipses in a periodic cell (core/include/slurry/placement.hpp).
#include <cmath>

#include "luax.hpp"
#include "slurry/placement.hpp"
#include "study.hpp"

namespace slurry::lua {

namespace {

template <int D>
int place(lua_State* L, const std::string& shape) {
  PlacementOptions<D> o;
  const std::string what = "random_placement";
  auto box = get_number_array(L, 1, "box", what, D);
  for (int k = 0; k < D; ++k) {
    require_positive(box[k], what + ".box[" + std::to_string(k + 1) + "]");
    o.box[k] = box[k];
  }
  const bool round = shape == "sphere" || shape == "disk";
  if (round) {
    if (has_field(L, 1, "axes")) throw ScriptError(what + ": a " + shape + " takes d, not axes");
    o.major = o.minor = get_number(L, 1, "d", what);
    require_positive(o.major, what + ".d");
  } else {
    if (has_field(L, 1, "d")) throw ScriptError(what + ": a " + shape + " takes axes = {major, minor}, not d");
    auto axes = get_number_array(L, 1, "axes", what, 2);
    require_positive(axes[0], what + ".axes[1]");
    require_positive(axes[1], what + ".axes[2]");
    o.major = axes[0];
    o.minor = axes[1];
  }
  const double vbody = body_volume<D>(o.major, o.minor);
  const bool has_n = has_field(L, 1, "n"), has_phi = has_field(L, 1, "phi");
  if (has_n == has_phi) throw ScriptError(what + ": give exactly one of n (number of bodies) and phi (volume fraction)");
  if (has_n) {
    const long long n = get_integer(L, 1, "n", what);
    if (n < 1 || n > 1000000) throw ScriptError(what + ".n must be in [1, 1e6], got " + std::to_string(n));
    o.n = static_cast<int>(n);
  } else {
    const double phi = get_number(L, 1, "phi", what);
    require_range(phi, 1e-9, 0.9, what + ".phi");
    o.n = std::max(1, static_cast<int>(std::lround(phi * o.box.prod() / vbody)));
  }
  const std::string orientation = get_enum(L, 1, "orientation", what, {"random", "aligned"}, "random");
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
  o.min_gap = get_number(L, 1, "min_gap", what, 0.0);
  if (o.min_gap < 0) throw ScriptError(what + ".min_gap must be >= 0");
  o.seed = static_cast<unsigned long>(get_integer(L, 1, "seed", what, 1));
  o.max_attempts = static_cast<long>(get_integer(L, 1, "max_attempts", what, 200000));
  if (o.max_attempts < 1) throw ScriptError(what + ".max_attempts must be >= 1");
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
  check_keys(L, 1, "random_placement",
             {"dim", "box", "shape", "d", "axes", "n", "phi", "orientation", "axis", "min_gap", "seed", "max_attempts"});
  const long long dim = get_integer(L, 1, "dim", "random_placement", 3);
  if (dim != 2 && dim != 3) throw ScriptError("random_placement.dim must be 2 or 3");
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
