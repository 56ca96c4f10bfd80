// slurry.reference: the theory the simulations are judged by (Jeffery orbits,
// dilute suspension viscosity, fits of orientation series). The C++ API is
// reference/include/slurry/reference/*.hpp; docs/reference.md documents both.
#include <cmath>
#include <string>
#include <vector>

#include "luax.hpp"
#include "options.hpp"
#include "slurry/reference/fit.hpp"
#include "slurry/reference/jeffery.hpp"
#include "slurry/reference/orbit.hpp"
#include "slurry/reference/statistics.hpp"
#include "slurry/reference/viscosity.hpp"
#include "study.hpp"

namespace slurry::lua {

namespace {

namespace ref = slurry::reference;

// --- argument helpers: messages name the function and the argument -------

void check_nargs(lua_State* L, const char* fn, int lo, int hi, const char* signature) {
  const int n = lua_gettop(L);
  if (n < lo || n > hi) {
    throw ScriptError(std::string(fn) + " takes " +
                      (lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi)) +
                      " arguments " + signature + ", got " + std::to_string(n));
  }
}

double arg_number(lua_State* L, int i, const char* fn, const char* name) {
  if (lua_type(L, i) != LUA_TNUMBER) {
    throw ScriptError(std::string(fn) + ": " + name + " must be a number, got " + luaL_typename(L, i));
  }
  const double v = lua_tonumber(L, i);
  if (!std::isfinite(v)) throw ScriptError(std::string(fn) + ": " + name + " must be finite");
  return v;
}

// A sequence of numbers (empty allowed: the C++ checks say what is wrong with it).
std::vector<double> arg_numbers(lua_State* L, int i, const std::string& name) {
  i = lua_absindex(L, i);
  if (!lua_istable(L, i)) throw ScriptError(name + " must be a list of numbers, got " + luaL_typename(L, i));
  const lua_Integer n = luaL_len(L, i);
  std::vector<double> v;
  v.reserve(static_cast<size_t>(n));
  for (lua_Integer k = 1; k <= n; ++k) {
    lua_geti(L, i, k);
    if (lua_type(L, -1) != LUA_TNUMBER) {
      std::string got = luaL_typename(L, -1);
      lua_pop(L, 1);
      throw ScriptError(name + "[" + std::to_string(k) + "] must be a number, got " + got);
    }
    v.push_back(lua_tonumber(L, -1));
    lua_pop(L, 1);
  }
  return v;
}

ref::Vec3 to_vec3(lua_State* L, int i, const std::string& name) {
  auto v = to_number_array(L, i, name, 3);
  return {v[0], v[1], v[2]};
}

void push_tensor(lua_State* L, const ref::SymTensor& a) {
  push_record(L, {{"xx", a[0]}, {"xy", a[1]}, {"xz", a[2]}, {"yy", a[3]}, {"yz", a[4]}, {"zz", a[5]}});
}

void set_number(lua_State* L, const char* key, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, key);
}
void set_integer(lua_State* L, const char* key, long long v) {
  lua_pushinteger(L, v);
  lua_setfield(L, -2, key);
}
void set_string(lua_State* L, const char* key, const std::string& v) {
  lua_pushstring(L, v.c_str());
  lua_setfield(L, -2, key);
}

// --- closed forms ---------------------------------------------------------

int l_jeffery_period(lua_State* L) {
  check_nargs(L, "jeffery_period", 2, 2, "(aspect, shear_rate)");
  lua_pushnumber(L, ref::jeffery_period(arg_number(L, 1, "jeffery_period", "aspect"),
                                        arg_number(L, 2, "jeffery_period", "shear_rate")));
  return 1;
}

// jeffery_angle(t, aspect, shear_rate [, phi0_deg]); t a number or a list.
int l_jeffery_angle(lua_State* L) {
  const char* fn = "jeffery_angle";
  check_nargs(L, fn, 3, 4, "(t, aspect, shear_rate [, phi0_deg])");
  const double r = arg_number(L, 2, fn, "aspect");
  const double g = arg_number(L, 3, fn, "shear_rate");
  const double phi0 = lua_gettop(L) >= 4 && !lua_isnil(L, 4) ? arg_number(L, 4, fn, "phi0") : 0.0;
  if (lua_istable(L, 1)) {
    const auto t = arg_numbers(L, 1, "jeffery_angle: t");
    lua_createtable(L, static_cast<int>(t.size()), 0);
    for (size_t k = 0; k < t.size(); ++k) {
      lua_pushnumber(L, ref::jeffery_angle(t[k], r, g, phi0));
      lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
    }
    return 1;
  }
  lua_pushnumber(L, ref::jeffery_angle(arg_number(L, 1, fn, "t (a number or a list of numbers)"), r, g, phi0));
  return 1;
}

int l_mean_projected_angle(lua_State* L) {
  check_nargs(L, "jeffery_mean_projected_angle", 1, 1, "(aspect)");
  lua_pushnumber(L, ref::jeffery_mean_projected_angle(arg_number(L, 1, "jeffery_mean_projected_angle", "aspect")));
  return 1;
}

int l_bretherton(lua_State* L) {
  check_nargs(L, "bretherton", 1, 1, "(aspect)");
  lua_pushnumber(L, ref::bretherton(arg_number(L, 1, "bretherton", "aspect")));
  return 1;
}

int l_projected_angle(lua_State* L) {
  check_nargs(L, "projected_angle", 1, 1, "({x, y, z})");
  lua_pushnumber(L, ref::projected_angle(to_vec3(L, 1, "projected_angle: p")));
  return 1;
}

int l_orbit_constant(lua_State* L) {
  check_nargs(L, "orbit_constant", 2, 2, "({x, y, z}, aspect)");
  lua_pushnumber(L, ref::orbit_constant(to_vec3(L, 1, "orbit_constant: p"),
                                        arg_number(L, 2, "orbit_constant", "aspect")));
  return 1;
}

template <double (*F)(double)>
int l_viscosity(lua_State* L, const char* fn) {
  check_nargs(L, fn, 1, 1, "(phi)");
  lua_pushnumber(L, F(arg_number(L, 1, fn, "phi")));
  return 1;
}
int l_einstein(lua_State* L) { return l_viscosity<ref::einstein>(L, "einstein"); }
int l_batchelor(lua_State* L) { return l_viscosity<ref::batchelor>(L, "batchelor"); }
int l_einstein_2d(lua_State* L) { return l_viscosity<ref::einstein_2d>(L, "einstein_2d"); }

// --- orbits and ensembles ---------------------------------------------------

ref::OdeTolerances get_tolerances(lua_State* L, const std::string& what, ref::OdeTolerances fallback) {
  return {get_number(L, 1, "rtol", what, fallback.rtol), get_number(L, 1, "atol", what, fallback.atol)};
}

int get_int_in(lua_State* L, const char* key, const std::string& what, long long fallback, long long lo,
               long long hi) {
  const long long v = get_integer(L, 1, key, what, fallback);
  if (v < lo || v > hi) {
    throw ScriptError(what + "." + key + " must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got " + std::to_string(v));
  }
  return static_cast<int>(v);
}

// jeffery_orbit{aspect=, shear_rate=1, p0={x,y,z}, t_end=, samples=200, rtol=1e-12, atol=1e-14}
int l_jeffery_orbit(lua_State* L) {
  const std::string what = "jeffery_orbit";
  check_nargs(L, "jeffery_orbit", 1, 1, "{aspect=, shear_rate=, p0=, t_end=, samples=, rtol=, atol=}");
  check_keys(L, 1, jeffery_orbit_options());
  ref::OrbitOptions o;
  o.aspect = get_number(L, 1, "aspect", what);
  o.shear_rate = get_number(L, 1, "shear_rate", what, 1.0);
  lua_getfield(L, 1, "p0");
  if (lua_isnil(L, -1)) throw ScriptError(what + ".p0 is required");
  o.p0 = to_vec3(L, -1, what + ".p0");
  lua_pop(L, 1);
  o.t_end = get_number(L, 1, "t_end", what);
  o.samples = get_int_in(L, "samples", what, o.samples, 1, 10'000'000);
  o.tol = get_tolerances(L, what, o.tol);
  study_of(L).enter_compute(L);
  const auto res = ref::jeffery_orbit(o);

  lua_createtable(L, static_cast<int>(res.samples.size()), 10);
  for (size_t k = 0; k < res.samples.size(); ++k) {
    const auto& s = res.samples[k];
    lua_createtable(L, 0, 6);
    set_number(L, "t", s.t);
    push_vector(L, s.p.data(), 3);
    lua_setfield(L, -2, "p");
    set_number(L, "phi", s.phi_deg);
    set_number(L, "projected", s.projected_deg);
    set_number(L, "theta", s.theta_deg);
    set_number(L, "C", s.orbit_constant);
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
  set_number(L, "aspect", res.aspect);
  set_number(L, "shear_rate", res.shear_rate);
  set_number(L, "rtol", res.rtol);
  set_number(L, "atol", res.atol);
  set_string(L, "method", res.method);
  set_integer(L, "steps", res.steps);
  set_integer(L, "rhs_evals", res.rhs_evals);
  set_number(L, "max_norm_drift", res.max_norm_drift);
  set_number(L, "period", ref::jeffery_period(res.aspect, res.shear_rate));
  return 1;
}

std::vector<ref::Vec3> get_axes(lua_State* L, int index, const std::string& name) {
  index = lua_absindex(L, index);
  if (!lua_istable(L, index)) throw ScriptError(name + " must be a list of {x, y, z}, got " + luaL_typename(L, index));
  const lua_Integer n = luaL_len(L, index);
  std::vector<ref::Vec3> out;
  for (lua_Integer k = 1; k <= n; ++k) {
    lua_geti(L, index, k);
    out.push_back(to_vec3(L, -1, name + "[" + std::to_string(k) + "]"));
    lua_pop(L, 1);
  }
  return out;
}

void push_axes(lua_State* L, const std::vector<ref::Vec3>& axes) {
  lua_createtable(L, static_cast<int>(axes.size()), 0);
  for (size_t k = 0; k < axes.size(); ++k) {
    push_vector(L, axes[k].data(), 3);
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
}

// jeffery_ensemble{aspect=, n=, strain=, seed=1, samples=10/strain, rtol=1e-7, atol=1e-9,
//                  window={strain_start, strain_end}, series=false, p0={{x,y,z}, ...}, batch=64}
int l_jeffery_ensemble(lua_State* L) {
  const std::string what = "jeffery_ensemble";
  check_nargs(L, "jeffery_ensemble", 1, 1, "{aspect=, n=, strain=, seed=, ...}");
  check_keys(L, 1, jeffery_ensemble_options());
  ref::EnsembleOptions o;
  o.aspect = get_number(L, 1, "aspect", what);
  o.strain = get_number(L, 1, "strain", what);
  const long long seed = get_integer(L, 1, "seed", what, 1);
  if (seed < 0) throw ScriptError(what + ".seed must be >= 0, got " + std::to_string(seed));
  o.seed = static_cast<unsigned long>(seed);
  o.samples = get_int_in(L, "samples", what, 0, 0, 10'000'000);
  o.tol = get_tolerances(L, what, o.tol);
  o.series = get_bool(L, 1, "series", what, false);
  o.batch = get_int_in(L, "batch", what, o.batch, 1, 4096);
  lua_getfield(L, 1, "p0");
  const bool explicit_p0 = !lua_isnil(L, -1);
  if (explicit_p0) o.p0 = get_axes(L, -1, what + ".p0");
  lua_pop(L, 1);
  if (explicit_p0) {
    if (has_field(L, 1, "n")) {
      const long long n = get_integer(L, 1, "n", what);
      if (n != static_cast<long long>(o.p0.size())) {
        throw ScriptError(what + ".n = " + std::to_string(n) + " but p0 holds " + std::to_string(o.p0.size()) +
                          " axes (give one of them)");
      }
    }
    if (has_field(L, 1, "seed")) throw ScriptError(what + ": seed has no use with explicit p0 (give one of them)");
  } else {
    o.n = get_int_in(L, "n", what, 0, 2, 100'000'000);
  }
  lua_getfield(L, 1, "window");
  if (!lua_isnil(L, -1)) {
    auto w = to_number_array(L, -1, what + ".window {strain_start, strain_end}", 2);
    o.window_start = w[0];
    o.window_end = w[1];
  }
  lua_pop(L, 1);
  study_of(L).enter_compute(L);
  const auto res = ref::jeffery_ensemble(o);

  lua_createtable(L, 0, 24);
  set_number(L, "mean_angle_deg", res.mean_angle_deg);
  set_number(L, "stderr_deg", res.stderr_deg);
  set_number(L, "std_deg", res.std_deg);
  set_integer(L, "n", res.n);
  set_number(L, "aspect", res.aspect);
  set_number(L, "strain", res.strain);
  lua_createtable(L, 2, 0);
  lua_pushnumber(L, res.window_start);
  lua_rawseti(L, -2, 1);
  lua_pushnumber(L, res.window_end);
  lua_rawseti(L, -2, 2);
  lua_setfield(L, -2, "window");
  set_integer(L, "samples", res.samples);
  if (res.explicit_p0) {
    set_string(L, "p0", "explicit");
  } else {
    set_string(L, "p0", "random");
    set_integer(L, "seed", static_cast<long long>(res.seed));
  }
  set_number(L, "rtol", res.rtol);
  set_number(L, "atol", res.atol);
  set_string(L, "method", res.method);
  push_tensor(L, res.a2);
  lua_setfield(L, -2, "tensor");
  push_tensor(L, res.a2_initial);
  lua_setfield(L, -2, "tensor_initial");
  set_number(L, "initial_angle_deg", res.initial_angle_deg);
  set_number(L, "long_time_deg", res.long_time_deg);
  set_integer(L, "steps", res.steps);
  set_integer(L, "batch", res.batch);
  set_number(L, "max_norm_drift", res.max_norm_drift);
  if (o.series) {
    lua_createtable(L, static_cast<int>(res.series.size()), 0);
    for (size_t k = 0; k < res.series.size(); ++k) {
      const auto& s = res.series[k];
      lua_createtable(L, 0, 8);
      set_number(L, "strain", s.strain);
      set_number(L, "angle_deg", s.angle_deg);
      static const char* names[] = {"xx", "xy", "xz", "yy", "yz", "zz"};
      for (int c = 0; c < 6; ++c) set_number(L, names[c], s.a2[c]);
      lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
    }
    lua_setfield(L, -2, "series");
  }
  return 1;
}

// random_orientations{n=, seed=1} -> { {x,y,z}, ... } (the ensemble's axes)
int l_random_orientations(lua_State* L) {
  const std::string what = "random_orientations";
  check_nargs(L, "random_orientations", 1, 1, "{n=, seed=}");
  check_keys(L, 1, random_orientations_options());
  const int n = get_int_in(L, "n", what, 0, 1, 100'000'000);
  const long long seed = get_integer(L, 1, "seed", what, 1);
  if (seed < 0) throw ScriptError(what + ".seed must be >= 0, got " + std::to_string(seed));
  push_axes(L, ref::random_orientations(n, static_cast<unsigned long>(seed)));
  return 1;
}

// --- fits -------------------------------------------------------------------

int l_fit_shear_rate(lua_State* L) {
  const char* fn = "fit_shear_rate";
  check_nargs(L, fn, 3, 4, "(t, phi_deg, aspect [, phi0_deg])");
  const auto t = arg_numbers(L, 1, "fit_shear_rate: t");
  const auto phi = arg_numbers(L, 2, "fit_shear_rate: phi_deg");
  const double r = arg_number(L, 3, fn, "aspect");
  const double phi0 = lua_gettop(L) >= 4 && !lua_isnil(L, 4) ? arg_number(L, 4, fn, "phi0") : 0.0;
  study_of(L).enter_compute(L);
  const auto f = ref::fit_shear_rate(t, phi, r, phi0);
  push_record(L, {{"rate", f.value},
                  {"rate_err", f.error},
                  {"rms_residual_deg", f.rms_residual_deg},
                  {"iterations", f.iterations},
                  {"n", static_cast<double>(t.size())}});
  return 1;
}

int l_fit_aspect(lua_State* L) {
  const char* fn = "fit_aspect";
  check_nargs(L, fn, 3, 4, "(t, phi_deg, shear_rate [, phi0_deg])");
  const auto t = arg_numbers(L, 1, "fit_aspect: t");
  const auto phi = arg_numbers(L, 2, "fit_aspect: phi_deg");
  const double g = arg_number(L, 3, fn, "shear_rate");
  const double phi0 = lua_gettop(L) >= 4 && !lua_isnil(L, 4) ? arg_number(L, 4, fn, "phi0") : 0.0;
  study_of(L).enter_compute(L);
  const auto f = ref::fit_aspect(t, phi, g, phi0);
  push_record(L, {{"aspect", f.value},
                  {"aspect_err", f.error},
                  {"rms_residual_deg", f.rms_residual_deg},
                  {"iterations", f.iterations},
                  {"n", static_cast<double>(t.size())}});
  return 1;
}

int l_fit_orbit(lua_State* L) {
  const char* fn = "fit_orbit";
  check_nargs(L, fn, 2, 3, "(t, phi_deg [, phi0_deg])");
  const auto t = arg_numbers(L, 1, "fit_orbit: t");
  const auto phi = arg_numbers(L, 2, "fit_orbit: phi_deg");
  const double phi0 = lua_gettop(L) >= 3 && !lua_isnil(L, 3) ? arg_number(L, 3, fn, "phi0") : 0.0;
  study_of(L).enter_compute(L);
  const auto f = ref::fit_orbit(t, phi, phi0);
  push_record(L, {{"rate", f.rate},
                  {"rate_err", f.rate_error},
                  {"aspect", f.aspect},
                  {"aspect_err", f.aspect_error},
                  {"correlation", f.correlation},
                  {"rms_residual_deg", f.rms_residual_deg},
                  {"iterations", f.iterations},
                  {"n", static_cast<double>(t.size())}});
  return 1;
}

int l_fit_period(lua_State* L) {
  const char* fn = "fit_period";
  check_nargs(L, fn, 2, 3, "(t, phi_deg [, phi_ref_deg])");
  const auto t = arg_numbers(L, 1, "fit_period: t");
  const auto phi = arg_numbers(L, 2, "fit_period: phi_deg");
  const double ref_deg = lua_gettop(L) >= 3 && !lua_isnil(L, 3) ? arg_number(L, 3, fn, "phi_ref") : 0.0;
  study_of(L).enter_compute(L);
  const auto p = ref::fit_period(t, phi, ref_deg);
  lua_createtable(L, 0, 7);
  set_number(L, "t0", p.t0);
  if (p.t90) set_number(L, "t90", *p.t90);
  if (p.t180) set_number(L, "t180", *p.t180);
  if (p.t270) set_number(L, "t270", *p.t270);
  if (p.t360) set_number(L, "t360", *p.t360);
  if (p.period) set_number(L, "period", *p.period);
  set_string(L, "from", p.from);
  return 1;
}

int l_block_average(lua_State* L) {
  const char* fn = "block_average";
  check_nargs(L, fn, 1, 2, "(series [, min_blocks])");
  const auto x = arg_numbers(L, 1, "block_average: series");
  const double mb = lua_gettop(L) >= 2 && !lua_isnil(L, 2) ? arg_number(L, 2, fn, "min_blocks") : 4.0;
  if (mb != std::floor(mb) || mb < 2 || mb > 1e9) {
    throw ScriptError("block_average: min_blocks must be an integer >= 2, got " + std::to_string(mb));
  }
  study_of(L).enter_compute(L);
  const auto r = ref::block_average(x, static_cast<int>(mb));
  lua_createtable(L, 0, 7);
  set_number(L, "mean", r.mean);
  set_number(L, "error", r.error);
  set_number(L, "naive_error", r.naive_error);
  set_integer(L, "block_size", r.block_size);
  set_integer(L, "blocks", r.blocks);
  set_integer(L, "n", r.n);
  lua_pushboolean(L, r.converged);
  lua_setfield(L, -2, "converged");
  return 1;
}

int l_fit_intrinsic_viscosity(lua_State* L) {
  const char* fn = "fit_intrinsic_viscosity";
  check_nargs(L, fn, 3, 4, "(phi, eta_rel, err [, c2])");
  const auto phi = arg_numbers(L, 1, "fit_intrinsic_viscosity: phi");
  const auto eta = arg_numbers(L, 2, "fit_intrinsic_viscosity: eta_rel");
  const auto err = arg_numbers(L, 3, "fit_intrinsic_viscosity: err");
  const double c2 = lua_gettop(L) >= 4 && !lua_isnil(L, 4) ? arg_number(L, 4, fn, "c2") : 6.2;
  study_of(L).enter_compute(L);
  const auto f = ref::fit_intrinsic_viscosity(phi, eta, err, c2);
  lua_createtable(L, 0, 7);
  set_number(L, "k", f.k);
  set_number(L, "error", f.error);
  set_number(L, "scaled_error", f.scaled_error);
  set_number(L, "chi2", f.chi2);
  set_integer(L, "dof", f.dof);
  set_integer(L, "n", f.n);
  set_number(L, "c2", c2);
  return 1;
}

}  // namespace

void open_reference_api(lua_State* L) {
  lua_newtable(L);
  set_functions(L, {{"jeffery_period", protect<l_jeffery_period>},
                    {"jeffery_angle", protect<l_jeffery_angle>},
                    {"jeffery_mean_projected_angle", protect<l_mean_projected_angle>},
                    {"bretherton", protect<l_bretherton>},
                    {"projected_angle", protect<l_projected_angle>},
                    {"orbit_constant", protect<l_orbit_constant>},
                    {"jeffery_orbit", protect<l_jeffery_orbit>},
                    {"jeffery_ensemble", protect<l_jeffery_ensemble>},
                    {"random_orientations", protect<l_random_orientations>},
                    {"einstein", protect<l_einstein>},
                    {"batchelor", protect<l_batchelor>},
                    {"einstein_2d", protect<l_einstein_2d>},
                    {"fit_shear_rate", protect<l_fit_shear_rate>},
                    {"fit_aspect", protect<l_fit_aspect>},
                    {"fit_orbit", protect<l_fit_orbit>},
                    {"fit_period", protect<l_fit_period>},
                    {"block_average", protect<l_block_average>},
                    {"fit_intrinsic_viscosity", protect<l_fit_intrinsic_viscosity>}});
  lua_pushstring(L, ref::kOrbitMethod);
  lua_setfield(L, -2, "method");
  lua_setfield(L, -2, "reference");
}

}  // namespace slurry::lua
