// sim:sample_grid{...} and the grid table it returns (grid:write_vti,
// grid:write_csv, slurry.write_vti); API in docs/lua-api.md, the
// interpolation in core/include/slurry/sample.hpp.
#include "bind_grid.hpp"

#include <algorithm>
#include <cmath>

#include "luax.hpp"
#include "options.hpp"
#include "slurry/vtk.hpp"
#include "study.hpp"

namespace slurry::lua {

namespace {
const char* kGridMeta = "slurry.grid";
const char* kAxes[] = {"x", "y", "z"};

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void push_numbers(lua_State* L, const std::vector<double>& v, size_t stride = 1, size_t offset = 0) {
  const size_t n = v.size() / stride;
  lua_createtable(L, static_cast<int>(n), 0);
  for (size_t k = 0; k < n; ++k) {
    lua_pushnumber(L, v[k * stride + offset]);
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
}

void push_axes(lua_State* L, const double* v, int dim) {
  lua_createtable(L, dim, 0);
  for (int a = 0; a < dim; ++a) {
    lua_pushnumber(L, v[a]);
    lua_rawseti(L, -2, a + 1);
  }
}

// The grid table: dim, n, lo, hi, spacing, count, time, fields, the point
// coordinates x, y[, z] and the fields (velocity as vx, vy[, vz]), each a
// list of `count` numbers in VTK order (x fastest).
void push_grid(lua_State* L, const SampledGrid& g) {
  const int dim = g.dim;
  lua_newtable(L);
  lua_pushinteger(L, dim);
  lua_setfield(L, -2, "dim");
  double hi[3];
  for (int a = 0; a < 3; ++a) {
    hi[a] = g.origin[a] + g.spacing[a] * (g.n[a] - 1);
  }
  lua_createtable(L, dim, 0);
  for (int a = 0; a < dim; ++a) {
    lua_pushinteger(L, g.n[a]);
    lua_rawseti(L, -2, a + 1);
  }
  lua_setfield(L, -2, "n");
  push_axes(L, g.origin.data(), dim);
  lua_setfield(L, -2, "lo");
  push_axes(L, hi, dim);
  lua_setfield(L, -2, "hi");
  push_axes(L, g.spacing.data(), dim);
  lua_setfield(L, -2, "spacing");
  lua_pushinteger(L, static_cast<lua_Integer>(g.points()));
  lua_setfield(L, -2, "count");
  lua_pushnumber(L, g.time);
  lua_setfield(L, -2, "time");
  lua_createtable(L, static_cast<int>(g.fields.size()), 0);
  for (size_t f = 0; f < g.fields.size(); ++f) {
    lua_pushstring(L, g.fields[f].name.c_str());
    lua_rawseti(L, -2, static_cast<lua_Integer>(f + 1));
  }
  lua_setfield(L, -2, "fields");
  const size_t np = g.points();
  for (int a = 0; a < dim; ++a) {
    lua_createtable(L, static_cast<int>(np), 0);
    for (size_t k = 0; k < np; ++k) {
      lua_pushnumber(L, g.coordinate(k, a));
      lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
    }
    lua_setfield(L, -2, kAxes[a]);
  }
  for (const auto& f : g.fields) {
    if (f.components == 1) {
      push_numbers(L, f.values);
      lua_setfield(L, -2, f.name.c_str());
    } else {
      for (int c = 0; c < f.components; ++c) {
        push_numbers(L, f.values, f.components, c);
        lua_setfield(L, -2, (std::string("v") + kAxes[c]).c_str());
      }
    }
  }
  luaL_setmetatable(L, kGridMeta);
}

// The grid table at `index` back as a SampledGrid (what write_vti and
// write_csv write, so a script may change or add values before writing).
SampledGrid read_grid(lua_State* L, int index, const std::string& what) {
  index = lua_absindex(L, index);
  if (!lua_istable(L, index)) throw ScriptError(what + ": expected a grid from sim:sample_grid{...}");
  SampledGrid g;
  const long long dim = get_integer(L, index, "dim", what + " grid");
  if (dim != 2 && dim != 3) throw ScriptError(what + ": grid.dim must be 2 or 3");
  g.dim = static_cast<int>(dim);
  const auto n = get_number_array(L, index, "n", what + " grid", g.dim);
  const auto lo = get_number_array(L, index, "lo", what + " grid", g.dim);
  const auto sp = get_number_array(L, index, "spacing", what + " grid", g.dim);
  for (int a = 0; a < g.dim; ++a) {
    if (!(n[a] >= 1 && n[a] == std::floor(n[a]))) throw ScriptError(what + ": grid.n must hold positive integers");
    g.n[a] = static_cast<int>(n[a]);
    g.origin[a] = lo[a];
    g.spacing[a] = sp[a];
  }
  g.time = get_number(L, index, "time", what + " grid", 0.0);
  const size_t np = g.points();
  lua_getfield(L, index, "fields");
  if (!lua_istable(L, -1)) throw ScriptError(what + ": grid.fields must list the field names");
  std::vector<std::string> names;
  for (lua_Integer k = 1; k <= luaL_len(L, -1); ++k) {
    lua_geti(L, -1, k);
    if (lua_type(L, -1) != LUA_TSTRING) throw ScriptError(what + ": grid.fields[" + std::to_string(k) + "] must be a string");
    names.push_back(lua_tostring(L, -1));
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  auto column = [&](const std::string& key) {
    lua_getfield(L, index, key.c_str());
    if (lua_isnil(L, -1)) throw ScriptError(what + ": grid." + key + " is missing");
    auto v = to_number_array(L, -1, what + ": grid." + key, static_cast<int>(np));
    lua_pop(L, 1);
    return v;
  };
  for (const auto& name : names) {
    GridField f;
    f.name = name;
    if (name == "velocity") {
      f.components = g.dim;
      f.values.resize(np * g.dim);
      for (int c = 0; c < g.dim; ++c) {
        const auto col = column(std::string("v") + kAxes[c]);
        for (size_t k = 0; k < np; ++k) f.values[k * g.dim + c] = col[k];
      }
    } else {
      f.values = column(name);
    }
    g.fields.push_back(std::move(f));
  }
  return g;
}

std::filesystem::path grid_path(lua_State* L, int index, const char* ext, const std::string& what) {
  std::string name = luaL_checkstring(L, index);
  auto path = output_file(L, name, what);
  if (path.extension() != ext) path += ext;
  return path;
}

// grid:write_vti(path) and slurry.write_vti(path, grid)
int grid_write_vti(lua_State* L) {
  const auto g = read_grid(L, 1, "write_vti");
  const auto path = grid_path(L, 2, ".vti", "write_vti");
  vtk::write_image(g, path);
  lua_pushstring(L, path.string().c_str());
  return 1;
}
int slurry_write_vti(lua_State* L) {
  const auto g = read_grid(L, 2, "slurry.write_vti");
  const auto path = grid_path(L, 1, ".vti", "slurry.write_vti");
  vtk::write_image(g, path);
  lua_pushstring(L, path.string().c_str());
  return 1;
}
// grid:write_csv(path [, { digits = 17 }])
int grid_write_csv(lua_State* L) {
  const auto g = read_grid(L, 1, "write_csv");
  const auto path = grid_path(L, 2, ".csv", "write_csv");
  long long digits = 17;
  if (!lua_isnoneornil(L, 3)) {
    check_keys(L, 3, write_csv_options());
    digits = opt_integer(L, 3, write_csv_options(), "digits");
  }
  vtk::write_grid_csv(g, path, static_cast<int>(digits));
  lua_pushstring(L, path.string().c_str());
  return 1;
}
}  // namespace

template <int D>
int sample_grid_lua(lua_State* L, Scene<D>& scene, int opts) {
  // Options as declared in sample_grid_options() (lua/options.cpp, docs/options.md).
  const OptionTable& opt = sample_grid_options();
  const std::string what = opt.name;
  GridSpec<D> spec;
  if (!lua_isnoneornil(L, opts)) {
    if (!lua_istable(L, opts)) throw ScriptError(what + ": options must be a table { n = {nx, ny}, ... }");
    check_keys(L, opts, opt);
  } else {
    lua_newtable(L);
    opts = lua_gettop(L);
  }
  // Default: the whole cell, points on both faces, n = the particles across.
  for (int a = 0; a < D; ++a) {
    spec.lo[a] = 0;
    spec.hi[a] = scene.cell().L[a];
    spec.n[a] = static_cast<int>(std::lround(scene.cell().L[a] / scene.config().dx)) + 1;
  }
  if (has_field(L, opts, "n")) {
    const auto n = get_number_array(L, opts, "n", what, D);
    for (int a = 0; a < D; ++a) {
      const std::string name = what + ".n[" + std::to_string(a + 1) + "]";
      if (n[a] != std::floor(n[a])) throw ScriptError(name + " must be an integer, got " + fmt(n[a]));
      check_bounds(n[a], opt.get("n"), name);
      spec.n[a] = static_cast<int>(n[a]);
    }
  }
  if (has_field(L, opts, "lo")) {
    const auto lo = get_number_array(L, opts, "lo", what, D);
    for (int a = 0; a < D; ++a) spec.lo[a] = lo[a];
  }
  if (has_field(L, opts, "hi")) {
    const auto hi = get_number_array(L, opts, "hi", what, D);
    for (int a = 0; a < D; ++a) spec.hi[a] = hi[a];
  }
  double total = 1;
  for (int a = 0; a < D; ++a) {
    std::string k = std::to_string(a + 1);  // "[a]" (not "[" + ...: GCC 12 -Wrestrict false positive)
    k.insert(k.begin(), '[');
    k.push_back(']');
    if (spec.lo[a] == spec.hi[a]) {
      if (spec.n[a] != 1) {
        throw ScriptError(what + ": lo" + k + " = hi" + k + " = " + fmt(spec.lo[a]) +
                          " is a plane: give n" + k + " = 1 there, or hi" + k + " > lo" + k);
      }
    } else if (!(spec.lo[a] < spec.hi[a])) {
      throw ScriptError(what + ": lo" + k + " = " + fmt(spec.lo[a]) + " must be below hi" + k + " = " + fmt(spec.hi[a]));
    } else if (spec.n[a] < 2) {
      throw ScriptError(what + ".n" + k + " = " + std::to_string(spec.n[a]) +
                        ": a grid needs at least 2 points along an axis with lo < hi");
    }
    total *= spec.n[a];
  }
  if (total > 5e7) throw ScriptError(what + ": " + fmt(total) + " grid points is more than 5e7");
  const std::string weights = opt_choice(L, opts, opt, "weights");
  spec.weights = weights == "linear" ? GridWeights::linear : GridWeights::shepard;
  lua_getfield(L, opts, "fields");
  if (lua_isnil(L, -1)) {
    spec.fields = {"velocity", "density", "pressure"};
    if (grid_field_unavailable(scene, "shear_rate").empty()) spec.fields.insert(spec.fields.begin() + 1, "shear_rate");
  } else {
    if (!lua_istable(L, -1)) throw ScriptError(what + ".fields: expected a list of field names");
    const auto& known = grid_fields();
    for (lua_Integer k = 1; k <= luaL_len(L, -1); ++k) {
      lua_geti(L, -1, k);
      if (lua_type(L, -1) != LUA_TSTRING) {
        throw ScriptError(what + ".fields[" + std::to_string(k) + "] must be a field name (a string)");
      }
      const std::string f = lua_tostring(L, -1);
      lua_pop(L, 1);
      const std::string why = grid_field_unavailable(scene, f);
      if (why == "unknown field") {
        std::string msg = what + ".fields: unknown field '" + f + "'";
        if (auto near = closest(f, known); !near.empty()) msg += " (did you mean '" + near + "'?)";
        msg += "; known:";
        for (const auto& k2 : known) msg += " " + k2;
        throw ScriptError(msg);
      }
      if (!why.empty()) throw ScriptError(what + ".fields: field '" + f + "': " + why);
      if (std::find(spec.fields.begin(), spec.fields.end(), f) == spec.fields.end()) spec.fields.push_back(f);
    }
    if (spec.fields.empty()) throw ScriptError(what + ".fields is empty");
  }
  lua_pop(L, 1);
  scene.prepare_bodies();  // members on their rigid motion (what the first step does first)
  push_grid(L, sample_grid(scene, spec));
  return 1;
}

template int sample_grid_lua(lua_State*, Scene<2>&, int);
template int sample_grid_lua(lua_State*, Scene<3>&, int);

void open_grid_api(lua_State* L) {
  luaL_newmetatable(L, kGridMeta);
  lua_newtable(L);
  set_functions(L, {{"write_vti", protect<grid_write_vti>}, {"write_csv", protect<grid_write_csv>}});
  lua_setfield(L, -2, "__index");
  lua_pop(L, 1);
  lua_pushcfunction(L, protect<slurry_write_vti>);
  lua_setfield(L, -2, "write_vti");
}

}  // namespace slurry::lua
