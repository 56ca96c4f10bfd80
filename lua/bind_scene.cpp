// slurry.scene{...}: the SPH scene as a Lua object (API in docs/lua-api.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <memory>
#include <iterator>
#include <numbers>
#include <utility>
#include <variant>

#include "bind_grid.hpp"
#include "luax.hpp"
#include "options.hpp"
#include "run_control.hpp"
#include "slurry/checkpoint.hpp"
#include "slurry/scene.hpp"
#include "slurry/vtk.hpp"
#include "study.hpp"

namespace slurry::lua {

namespace {
const char* kSceneMeta = "slurry.scene";

struct LuaScene {
  std::variant<std::unique_ptr<Scene<2>>, std::unique_ptr<Scene<3>>> scene;
  int dim = 2;
};

LuaScene& check_scene(lua_State* L, int index = 1) {
  auto* s = static_cast<LuaScene**>(luaL_checkudata(L, index, kSceneMeta));
  if (!*s) throw ScriptError("scene used after it was released");
  return **s;
}

template <class F>
auto visit_scene(lua_State* L, F&& f) {
  return std::visit([&](auto& ptr) { return f(*ptr); }, check_scene(L).scene);
}


template <int D>
SceneConfig<D> read_config(lua_State* L, int t) {
  // Every option as declared in scene_options() / fluid_options() (lua/options.cpp, docs/options.md).
  const OptionTable& opt = scene_options();
  SceneConfig<D> c;
  auto box = get_number_array(L, t, "box", "scene", D);
  for (int k = 0; k < D; ++k) {
    check_bounds(box[k], opt.get("box"), "scene.box[" + std::to_string(k + 1) + "]");
    c.box[k] = box[k];
  }
  c.dx = opt_number(L, t, opt, "dx");
  c.h = opt_number(L, t, opt, "h", c.dx);
  if (c.h < 0.5 * c.dx || c.h > 3.0 * c.dx) {
    throw ScriptError("scene.h = " + std::to_string(c.h) + " m: h/dx = " + std::to_string(c.h / c.dx) +
                      " lies outside [0.5, 3] (too few or too many neighbours)");
  }
  c.kernel = opt_choice(L, t, opt, "kernel") == "cubic_spline"
                 ? KernelType::cubic_spline
                 : KernelType::wendland_c2;
  std::string model = opt_choice(L, t, opt, "viscosity_model");
  c.fluid.viscosity_model = model == "central"         ? ViscosityModel::central
                            : model == "stress_tensor" ? ViscosityModel::stress_tensor
                            : model == "stabilised"    ? ViscosityModel::stabilised
                                                       : ViscosityModel::morris;
  c.fluid.stabilisation = opt_number(L, t, opt, "stabilisation");
  c.fluid.pressure_gradient = opt_choice(L, t, opt, "pressure_gradient") == "renormalised"
                                  ? PressureGradient::renormalised
                                  : PressureGradient::symmetric;
  if (has_field(L, t, "stabilisation") && model != "stabilised") {
    throw ScriptError("scene.stabilisation applies only to viscosity_model = \"stabilised\"");
  }
  lua_getfield(L, t, "fluid");
  if (!lua_istable(L, -1)) throw ScriptError("scene.fluid: expected a table {viscosity = ..., density = ...}");
  const int f = lua_gettop(L);
  const OptionTable& fluid = fluid_options();
  check_keys(L, f, fluid);
  c.fluid.viscosity = opt_number(L, f, fluid, "viscosity");
  c.fluid.density = opt_number(L, f, fluid, "density");
  if (has_field(L, f, "sound_speed")) c.fluid.sound_speed = opt_number(L, f, fluid, "sound_speed");
  c.fluid.background_pressure = opt_number(L, f, fluid, "background_pressure");
  c.fluid.eos = opt_choice(L, f, fluid, "eos") == "linear" ? EquationOfState::linear : EquationOfState::tait;
  c.fluid.tait_gamma = opt_number(L, f, fluid, "tait_gamma");
  lua_pop(L, 1);
  c.fluid.shifting = opt_number(L, t, opt, "shifting");
  const std::string near = opt_choice(L, t, opt, "shifting_near_bodies");
  c.fluid.shifting_near_bodies = near == "tangential" ? FluidConfig::NearBodies::tangential
                                 : near == "none"     ? FluidConfig::NearBodies::none
                                                      : FluidConfig::NearBodies::full;
  c.fluid.shifting_away_from_bodies = opt_choice(L, t, opt, "shifting_away_from_bodies") == "none"
                                          ? FluidConfig::AwayFromBodies::none
                                          : FluidConfig::AwayFromBodies::full;
  c.shear_rate = opt_number(L, t, opt, "shear_rate");
  c.dt_safety = opt_number(L, t, opt, "dt_safety");
  c.jitter = opt_number(L, t, opt, "jitter");
  c.seed = static_cast<unsigned long>(opt_integer(L, t, opt, "seed"));
  c.renumber_every = static_cast<int>(opt_integer(L, t, opt, "renumber_every"));
  c.neighbour_skin = opt_number(L, t, opt, "neighbour_skin");
  c.contact_range = opt_number(L, t, opt, "contact_range");
  c.contact_force = opt_number(L, t, opt, "contact_force");
  const std::string integrator = opt_choice(L, t, opt, "integrator");
  c.integrator = integrator == "imex" ? Integrator::imex : Integrator::explicit_kdk;
  for (const char* key :
       {"implicit_tolerance", "implicit_max_iterations", "implicit_acoustic_factor", "implicit_preconditioner",
        "implicit_preconditioner_blocks", "implicit_advective_speed", "implicit_force_displacement"}) {
    if (has_field(L, t, key) && c.integrator != Integrator::imex) {
      throw ScriptError(std::string("scene.") + key + " applies only to integrator = \"imex\"");
    }
  }
  c.implicit_tolerance = opt_number(L, t, opt, "implicit_tolerance");
  c.implicit_max_iterations = static_cast<int>(opt_integer(L, t, opt, "implicit_max_iterations"));
  c.implicit_preconditioner_blocks = static_cast<int>(opt_integer(L, t, opt, "implicit_preconditioner_blocks"));
  c.implicit_acoustic_factor = opt_number(L, t, opt, "implicit_acoustic_factor");
  c.implicit_force_displacement = opt_number(L, t, opt, "implicit_force_displacement");
  const std::string preconditioner = opt_choice(L, t, opt, "implicit_preconditioner");
  c.implicit_preconditioner = preconditioner == "diagonal"    ? ImplicitPreconditioner::diagonal
                              : preconditioner == "laplacian" ? ImplicitPreconditioner::nearest_laplacian
                                                              : ImplicitPreconditioner::automatic;
  c.implicit_advective_speed =
      opt_choice(L, t, opt, "implicit_advective_speed") == "peculiar" ? AdvectiveSpeed::peculiar : AdvectiveSpeed::imposed;

  using Start = typename SceneConfig<D>::Start;
  lua_getfield(L, t, "initial_velocity");
  if (lua_isnil(L, -1)) {
    c.start = c.shear_rate != 0 ? Start::shear : Start::rest;
  } else if (lua_type(L, -1) == LUA_TSTRING) {
    std::string s = get_enum(L, t, "initial_velocity", "scene", {"shear", "rest"});
    c.start = s == "shear" ? Start::shear : Start::rest;
  } else if (lua_isfunction(L, -1)) {
    c.start = Start::function;
    // Called once per particle while the scene is built; errors keep their location.
    c.initial_velocity = [L, fn = lua_gettop(L)](const Vec<D>& x) {
      lua_pushvalue(L, fn);
      for (int k = 0; k < D; ++k) lua_pushnumber(L, x[k]);
      if (lua_pcall(L, D, D, 0) != LUA_OK) {
        std::string msg = lua_tostring(L, -1) ? lua_tostring(L, -1) : "error in initial_velocity";
        lua_pop(L, 1);
        throw LocatedError(msg);
      }
      Vec<D> v;
      for (int k = 0; k < D; ++k) {
        if (lua_type(L, -D + k) != LUA_TNUMBER) {
          lua_pop(L, D);
          throw ScriptError("scene.initial_velocity must return " + std::to_string(D) + " numbers");
        }
        v[k] = lua_tonumber(L, -D + k);
      }
      lua_pop(L, D);
      return v;
    };
    // Keep the function on the stack until the scene is built (the caller pops).
    return c;
  } else {
    throw ScriptError("scene.initial_velocity: expected \"shear\", \"rest\" or function(x, y[, z]) -> vx, vy[, vz]");
  }
  lua_pop(L, 1);
  if (c.start == Start::shear && c.shear_rate == 0) {
    throw ScriptError("scene.initial_velocity = \"shear\" needs a non-zero shear_rate");
  }
  return c;
}

int scene_new(lua_State* L) {
  study_of(L).enter_compute(L);
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_settop(L, 1);
  check_keys(L, 1, scene_options());
  const long long dim = opt_integer(L, 1, scene_options(), "dim");
  auto holder = std::make_unique<LuaScene>();
  holder->dim = static_cast<int>(dim);
  try {
    if (dim == 2) {
      holder->scene = std::make_unique<Scene<2>>(read_config<2>(L, 1));
    } else {
      holder->scene = std::make_unique<Scene<3>>(read_config<3>(L, 1));
    }
  } catch (const std::invalid_argument& e) {
    throw ScriptError(std::string("scene: ") + e.what());
  } catch (const SimulationError& e) {
    throw ScriptError(std::string("scene: ") + e.what());
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const LocatedError*>(&e) || dynamic_cast<const ScriptError*>(&e)) throw;
    throw ScriptError(std::string("scene: ") + e.what());
  }
  lua_settop(L, 1);
  auto** ud = static_cast<LuaScene**>(lua_newuserdatauv(L, sizeof(LuaScene*), 0));
  *ud = holder.release();
  luaL_setmetatable(L, kSceneMeta);
  return 1;
}

int scene_gc(lua_State* L) {
  auto** s = static_cast<LuaScene**>(luaL_checkudata(L, 1, kSceneMeta));
  delete *s;
  *s = nullptr;
  return 0;
}

}  // namespace

// A path inside the output folder for `what` (no absolute paths, no "..",
// as slurry.output_path); folders created.
std::filesystem::path output_file(lua_State* L, const std::string& name, const std::string& what) {
  if (name.empty() || name.find("..") != std::string::npos || name[0] == '/') {
    throw ScriptError(what + ": '" + name + "' must be a relative name inside the output folder");
  }
  auto path = study_of(L).out_dir() / name;
  std::filesystem::create_directories(path.parent_path());
  return path;
}

namespace {

// fields = {"velocity", ...}: each a known field available in this scene.
template <int D>
std::vector<std::string> read_fields(lua_State* L, int index, const std::string& what, const Scene<D>& scene) {
  if (lua_isnoneornil(L, index)) return vtk::default_fields(scene);
  if (!lua_istable(L, index)) throw ScriptError(what + ": expected a list of field names");
  std::vector<std::string> fields = {"position"};
  const auto& known = vtk::particle_fields();
  const lua_Integer n = luaL_len(L, index);
  for (lua_Integer k = 1; k <= n; ++k) {
    lua_geti(L, index, k);
    if (lua_type(L, -1) != LUA_TSTRING) throw ScriptError(what + "[" + std::to_string(k) + "] must be a field name (a string)");
    const std::string f = lua_tostring(L, -1);
    lua_pop(L, 1);
    const std::string why = vtk::unavailable(scene, f);
    if (why == "unknown field") {
      std::string msg = what + ": unknown field '" + f + "'";
      if (auto near = closest(f, known); !near.empty()) msg += " (did you mean '" + near + "'?)";
      msg += "; known:";
      for (const auto& k2 : known) msg += " " + k2;
      throw ScriptError(msg);
    }
    if (!why.empty()) throw ScriptError(what + ": field '" + f + "': " + why);
    if (std::find(fields.begin(), fields.end(), f) == fields.end()) fields.push_back(f);
  }
  return fields;
}

// "dir/" -> dir/particles; "dir/name" -> dir/name (files name_000012.vtu, name.pvd).
std::filesystem::path snapshot_prefix(lua_State* L, const std::string& path) {
  if (!path.empty() && path.back() == '/') return output_file(L, path + "particles", "run.snapshots.path");
  return output_file(L, path, "run.snapshots.path");
}

// sim:write_vtu(path [, fields]): one snapshot now; with bodies also <stem>_bodies.vtu.
int scene_write_vtu(lua_State* L) {
  check_scene(L);
  std::string name = luaL_checkstring(L, 2);
  auto path = output_file(L, name, "write_vtu");
  if (path.extension() != ".vtu") path += ".vtu";
  visit_scene(L, [&](auto& s) {
    const auto fields = read_fields(L, 3, "write_vtu fields", s);
    s.prepare_bodies();  // members on their rigid motion (what the first step does first)
    vtk::write_particles(s, path, fields);
    if (s.body_count() > 0) {
      auto bodies = path;
      bodies.replace_filename(path.stem().string() + "_bodies.vtu");
      vtk::write_bodies(s, bodies);
    }
    return 0;
  });
  lua_pushstring(L, path.string().c_str());
  return 1;
}

// sim:sample_grid{ n =, lo =, hi =, fields =, weights = } -> grid table (bind_grid.cpp)
int scene_sample_grid(lua_State* L) {
  check_scene(L);
  return visit_scene(L, [&](auto& s) { return sample_grid_lua(L, s, 2); });
}

// sim:run{ t_end =, dt =, sample_every =, on_sample = function(s) end,
//          snapshots = { every =, fields =, path = }, checkpoint = { every_steps =, every_seconds =, path = } }
int scene_run(lua_State* L) {
  check_scene(L);
  Study& study = study_of(L);
  if (const int signo = study.interrupted()) {
    // A pcall in the script caught the interruption; Ctrl-C must still end the study.
    throw ScriptError(std::string("sim:run: the study was interrupted by ") + signal_name(signo) +
                      " during an earlier run (the script caught that error); no further run starts");
  }
  study.enter_compute(L);
  luaL_checktype(L, 2, LUA_TTABLE);
  lua_settop(L, 2);
  // Options as declared in run_options(), snapshot_options(), checkpoint_options() (lua/options.cpp).
  const OptionTable& opt = run_options();
  check_keys(L, 2, opt);
  const long run_index = study.next_run_index();
  const double t_end = opt_number(L, 2, opt, "t_end");
  std::optional<double> dt;
  if (has_field(L, 2, "dt")) dt = opt_number(L, 2, opt, "dt");
  const double every = opt_number(L, 2, opt, "sample_every");

  // snapshots = { every = <s>, fields = {...}, path = "snapshots/" }
  double snap_every = 0;
  std::vector<std::string> snap_fields;
  std::filesystem::path snap_prefix;
  lua_getfield(L, 2, "snapshots");
  if (!lua_isnil(L, -1)) {
    const int t = lua_gettop(L);
    check_keys(L, t, snapshot_options());
    snap_every = opt_number(L, t, snapshot_options(), "every");
    lua_getfield(L, t, "fields");
    snap_fields = visit_scene(L, [&](auto& s) { return read_fields(L, lua_gettop(L), "run.snapshots.fields", s); });
    lua_pop(L, 1);
    snap_prefix = snapshot_prefix(L, get_string(L, t, "path", "run.snapshots", "snapshots/"));
  }
  lua_pop(L, 1);

  // checkpoint = { every_steps = N, every_seconds = S, path = "checkpoint.slcp" }
  long ck_steps = 0;
  double ck_seconds = 0;
  std::filesystem::path ck_path;
  lua_getfield(L, 2, "checkpoint");
  if (!lua_isnil(L, -1)) {
    const int t = lua_gettop(L);
    const OptionTable& ck = checkpoint_options();
    check_keys(L, t, ck);
    if (!has_field(L, t, "every_steps") && !has_field(L, t, "every_seconds")) {
      throw ScriptError("run.checkpoint needs every_steps = N and/or every_seconds = S (wall-clock)");
    }
    if (has_field(L, t, "every_steps")) ck_steps = static_cast<long>(opt_integer(L, t, ck, "every_steps"));
    if (has_field(L, t, "every_seconds")) ck_seconds = opt_number(L, t, ck, "every_seconds");
    ck_path = output_file(L, get_string(L, t, "path", "run.checkpoint", "checkpoint.slcp"), "run.checkpoint.path");
  }
  lua_pop(L, 1);
  const bool checkpointing = ck_steps > 0 || ck_seconds > 0;

  lua_getfield(L, 2, "on_sample");
  const bool has_cb = !lua_isnil(L, -1);
  if (has_cb && !lua_isfunction(L, -1)) throw ScriptError("run.on_sample: expected a function(scene)");
  const int cb = lua_gettop(L);
  if (has_cb && every <= 0) throw ScriptError("run.on_sample needs run.sample_every > 0");
  const double now = visit_scene(L, [](auto& s) { return s.time(); });
  if (!(t_end > now)) {
    throw ScriptError("run.t_end = " + std::to_string(t_end) + " s is not after the scene's time " +
                      std::to_string(now) + " s");
  }
  // Never a hang: a run that would need more steps (or samples) than the
  // user allows stops before it starts, with the estimate.
  const double max_steps = opt_number(L, 2, opt, "max_steps");
  const double dt_estimate =
      dt ? *dt : visit_scene(L, [](auto& s) { return s.config().dt_safety * s.limits().chosen(); });
  const double steps_needed = (t_end - now) / dt_estimate;
  if (!(steps_needed <= max_steps)) {
    std::ostringstream m;
    m.precision(3);
    visit_scene(L, [&](auto& s) {
      const auto l = s.limits();
      const auto& c = s.config();
      // The cost, from steps timed on a copy (the scene itself is untouched):
      // one to warm up (the first builds the neighbour cells and bodies), the
      // mean of the next three.
      double step_s = 0;
      try {
        auto probe = s;
        probe.step(dt_estimate);
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < 3; ++k) probe.step(dt_estimate);
        step_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 3;
      } catch (const std::exception&) {
        step_s = 0;  // the estimate is optional; the refusal is not
      }
      m << "run would need about " << steps_needed << " steps of dt = " << dt_estimate << " s to reach t_end = "
        << t_end << " s, more than run.max_steps = " << max_steps;
      if (step_s > 0) {
        const double wall = steps_needed * step_s;
        m << " (about ";
        if (wall < 120) {
          m << wall << " s";
        } else if (wall < 7200) {
          m << wall / 60 << " min";
        } else if (wall < 2 * 86400 * 365) {
          m << wall / 3600 << " h";
        } else {
          m << wall / (86400 * 365) << " years";
        }
        m << " of wall time at the " << step_s << " s a step took here)";
      }
      m << ". Limits: acoustic " << l.acoustic << " s, viscous " << l.viscous << " s, force " << l.force << " s";
      if (dt) {
        m << "; the step is the given run.dt";
      } else if (l.implicit) {
        m << "; integrator \"imex\": the step is set by "
          << (l.force <= std::min(l.acoustic_factor * l.acoustic, l.advective)
                  ? "the force limit 0.25 sqrt(h/|a|max)"
                  : l.advective <= l.acoustic_factor * l.acoustic
                        ? (c.implicit_advective_speed == AdvectiveSpeed::peculiar
                               ? "the advective limit 0.25 h/v_adv (v_adv: the largest speed relative to the imposed "
                                 "flow + rate 2h)"
                               : "the advective limit 0.25 h/v_ref (in a sheared cell implicit_advective_speed = "
                                 "\"peculiar\" bounds the relative motion instead; docs/integrators.md)")
                        : "implicit_acoustic_factor x the acoustic limit 0.25 h/c0 (a larger factor gives longer, "
                          "costlier steps; docs/integrators.md)");
      } else if (l.viscous <= l.acoustic && l.viscous <= l.force) {
        // The viscous limit grows linearly with the density: density scaling
        // (the paper's) is valid while the particle Reynolds number stays small.
        const double re = s.body_count() > 0 ? s.body_reynolds() : s.reynolds();
        const char* re_name = s.body_count() > 0 ? "particle Reynolds number rate a^2 rho0/eta" : "cell Reynolds number";
        m << "; the step is set by the explicit viscous limit 0.125 h^2 rho0/eta (with the operator's factor) at "
          << re_name << " " << re;
        const double target = 0.1;
        if (re < target && re > 0) {
          const double rho = c.fluid.density * target / re;
          const auto ls = s.limits_at_density(rho);
          m << ". Remedy: density scaling; fluid.density = " << rho << " kg/m^3 (x" << rho / c.fluid.density
            << ") gives Re ~" << target << " and about " << (t_end - now) / (c.dt_safety * ls.chosen())
            << " steps (valid while Re stays small; physics.md section 6)";
        } else {
          m << ". Remedy: a coarser h (the viscous limit grows as h^2)";
        }
        // The imex integrator has no viscous limit (docs/integrators.md).
        const double imex_dt = c.dt_safety * std::min({SceneConfig<std::decay_t<decltype(s)>::dimension>{}
                                                                   .implicit_acoustic_factor * l.acoustic,
                                                               0.25 * c.h / s.reference_speed(), l.force});
        m << "; or integrator = \"imex\" (implicit viscosity and pressure, no viscous limit): about "
          << (t_end - now) / imex_dt << " steps of " << imex_dt << " s at the default implicit_acoustic_factor";
      } else if (l.acoustic <= l.force) {
        m << "; the step is set by the acoustic limit 0.25 h/c0 (c0 = " << s.sound_speed()
          << " m/s): a lower fluid.sound_speed (keeping Mach = v_max/c0 <= 0.1) or a coarser h";
      } else {
        m << "; the step is set by the force limit 0.25 sqrt(h/|a|max): a large acceleration somewhere";
      }
      return 0;
    });
    m << "; or shorten the run, or raise max_steps";
    throw ScriptError(m.str());
  }
  if (every > 0 && (t_end - now) / every > 1e8) {
    throw ScriptError("run.sample_every = " + std::to_string(every) + " s would call on_sample more than 1e8 times");
  }
  RunHooks hooks;
  if (has_cb) {
    hooks.on_sample = [L, cb] {
      lua_pushvalue(L, cb);
      lua_pushvalue(L, 1);
      if (lua_pcall(L, 1, 0, 0) != LUA_OK) {
        std::string msg = lua_tostring(L, -1) ? lua_tostring(L, -1) : "error in on_sample";
        lua_pop(L, 1);
        throw LocatedError(msg);
      }
    };
  }

  // Resuming, and this is the run the checkpoint was written in: the scene,
  // the run's progress and on_sample's variables continue from it.
  RunProgress resumed;
  long snaps_taken = 0;
  if (const ResumeState* rs = study.resume_for(run_index)) {
    try {
      StateReader r(rs->run_state, rs->file.string());
      resumed.load(r);
      snaps_taken = static_cast<long>(r.get<std::int64_t>("snapshot count"));
      visit_scene(L, [&](auto& s) {
        s.load_state(r);
        return 0;
      });
      if (!r.done()) r.fail("unexpected data after the scene (corrupt file)");
      if (resumed.t_end != t_end) {
        r.fail("its run goes to t_end = " + std::to_string(resumed.t_end) + " s, this run{} to " +
               std::to_string(t_end) + " s");
      }
      if (has_cb) restore_upvalues(L, cb, rs->lua_state, rs->file.string());
    } catch (const CheckpointError& e) {
      throw ScriptError(std::string("--resume: ") + e.what());
    }
    study.finish_restore(L);
    hooks.resume = &resumed;
  }

  const bool quiet = study.quiet();
  const double t0 = hooks.resume ? resumed.t0 : now;
  ProgressLine progress(quiet, t0, t_end);
  auto last_checkpoint = std::chrono::steady_clock::now();
  auto write_checkpoint = [&](const RunProgress& p) {
    StateWriter w;
    study.save_study_state(w, run_index, has_cb ? capture_upvalues(L, cb) : std::string());
    p.save(w);
    w.put<std::int64_t>(snaps_taken);
    const auto [dim, particles] = visit_scene(L, [&](auto& s) {
      s.save_state(w);
      return std::pair<std::uint32_t, std::uint64_t>(std::remove_reference_t<decltype(s)>::dimension, s.size());
    });
    write_checkpoint_file(ck_path, {kCheckpointVersion, dim, particles}, w.bytes());
    last_checkpoint = std::chrono::steady_clock::now();
  };
  // Snapshot k at the first step end at or after t0 + k every (the steps are
  // not shortened for it: the run is the same with or without snapshots).
  const double tol = 1e-12 * std::max(1.0, std::fabs(t_end));
  auto snapshot_if_due = [&](double t) {
    if (snap_every <= 0 || t < t0 + snaps_taken * snap_every - tol) return;
    while (t0 + snaps_taken * snap_every <= t + tol) ++snaps_taken;
    if (study.replaying()) return;  // a replayed run's snapshots are on disk already
    auto& series = study.snapshot_series()[output_key(snap_prefix)];
    char num[32];
    std::snprintf(num, sizeof num, "_%06zu.vtu", series.particles.size());
    const std::string stem = snap_prefix.filename().string();
    const auto dir = snap_prefix.parent_path();
    visit_scene(L, [&](auto& s) {
      s.prepare_bodies();  // members on their rigid motion (what the first step does first)
      vtk::write_particles(s, dir / (stem + num), snap_fields);
      series.particles.push_back({s.time(), stem + num});
      vtk::write_pvd(dir / (stem + ".pvd"), series.particles);
      if (s.body_count() > 0) {
        vtk::write_bodies(s, dir / (stem + "_bodies" + num));
        series.bodies.push_back({s.time(), stem + "_bodies" + num});
        vtk::write_pvd(dir / (stem + "_bodies.pvd"), series.bodies);
      }
      return 0;
    });
  };
  if (!hooks.resume) snapshot_if_due(now);
  hooks.after_step = [&](const RunProgress& p) {
    const double t = visit_scene(L, [](auto& s) { return s.time(); });
    snapshot_if_due(t);
    const bool replaying = study.replaying();
    const int signo = InterruptGuard::pending();
    if (checkpointing && !replaying) {
      const bool due_steps = ck_steps > 0 && p.stats.steps % ck_steps == 0;
      const bool due_wall =
          ck_seconds > 0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count() >= ck_seconds;
      if (due_steps || due_wall || signo) write_checkpoint(p);
    }
    progress.update(t, p.stats.steps, p.stats.operator_applications, [&] {
      // The step the automatic choice takes next and the limit that sets it
      // (samples and t_end may shorten a step further).
      if (dt) return std::string("dt given");
      return visit_scene(L, [](auto& s) {
        const auto l = s.limits();
        char note[96];
        std::snprintf(note, sizeof note, "dt %.3g s (%s limit)", s.config().dt_safety * l.chosen(), l.binding());
        return std::string(note);
      });
    });
    if (signo) {
      progress.finish();
      std::ostringstream m;
      m << "interrupted by " << signal_name(signo) << " at step " << p.stats.steps << " of this run, t = " << t
        << " s (t_end = " << t_end << " s)";
      if (checkpointing && !replaying) {
        std::string cmd = "slurry run " + study.options().script.string();
        for (const auto& name : study.options().override_order) cmd += " " + name + "=" + study.options().overrides.at(name);
        m << "; checkpoint written to " << ck_path.string() << "; resume with: " << cmd << " --resume "
          << ck_path.string();
      } else if (replaying) {
        m << " while replaying towards the checkpoint, which is unchanged: resume from it again";
      } else {
        m << "; no checkpoint (run{ checkpoint = { every_steps = N } } writes them)";
      }
      study.set_interrupted(signo);
      throw ScriptError(m.str());
    }
  };

  std::vector<std::string> warnings;
  RunStats stats;
  try {
    InterruptGuard guard;
    stats = visit_scene(L, [&](auto& s) { return s.run(t_end, dt, every, hooks, &warnings); });
  } catch (const SimulationError& e) {
    progress.finish();
    throw ScriptError(e.what());
  } catch (const CheckpointError& e) {
    progress.finish();
    throw ScriptError(e.what());
  }
  progress.finish();
  for (const auto& w : warnings) {
    if (!quiet) std::cerr << script_where(L) << "warning: " << w << "\n";
  }
  visit_scene(L, [&](auto& s) {
    push_record(L, {{"steps", static_cast<double>(stats.steps)},
                    {"wall_time_s", stats.wall_time_s},
                    {"dt_min", stats.dt_min},
                    {"dt_max", stats.dt_max},
                    {"rho_min", stats.rho_min_ratio},
                    {"rho_max", stats.rho_max_ratio},
                    {"Mach", stats.max_speed / s.sound_speed()},
                    {"Re", s.reynolds()},
                    {"particle_steps_per_s", stats.wall_time_s > 0 ? stats.steps * double(s.size()) / stats.wall_time_s : 0.0},
                    {"operator_applications", static_cast<double>(stats.operator_applications)},
                    {"operator_applications_per_step",
                     stats.steps > 0 ? static_cast<double>(stats.operator_applications) / stats.steps : 0.0},
                    {"max_operator_applications", static_cast<double>(stats.max_operator_applications)}});
    return 0;
  });
  lua_createtable(L, static_cast<int>(warnings.size()), 0);
  for (size_t k = 0; k < warnings.size(); ++k) {
    lua_pushstring(L, warnings[k].c_str());
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
  lua_setfield(L, -2, "warnings");
  return 1;
}

int scene_time(lua_State* L) {
  lua_pushnumber(L, visit_scene(L, [](auto& s) { return s.time(); }));
  return 1;
}
int scene_steps(lua_State* L) {
  lua_pushinteger(L, visit_scene(L, [](auto& s) { return s.steps(); }));
  return 1;
}
int scene_dt(lua_State* L) {
  lua_pushnumber(L, visit_scene(L, [](auto& s) { return s.last_dt() > 0 ? s.last_dt() : s.config().dt_safety * s.limits().chosen(); }));
  return 1;
}
int scene_particle_count(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(visit_scene(L, [](auto& s) { return s.size(); })));
  return 1;
}
int scene_kinetic_energy(lua_State* L) {
  lua_pushnumber(L, visit_scene(L, [](auto& s) { return s.kinetic_energy(); }));
  return 1;
}
int scene_peculiar_kinetic_energy(lua_State* L) {
  lua_pushnumber(L, visit_scene(L, [](auto& s) { return s.peculiar_kinetic_energy(); }));
  return 1;
}

template <int D>
void push_tensor(lua_State* L, const Mat<D>& m) {
  static const char* names[] = {"x", "y", "z"};
  lua_createtable(L, 0, D * D);
  for (int a = 0; a < D; ++a) {
    for (int b = 0; b < D; ++b) {
      std::string key = std::string(names[a]) + names[b];
      lua_pushnumber(L, m(a, b));
      lua_setfield(L, -2, key.c_str());
    }
  }
}

int scene_stress(lua_State* L) {
  visit_scene(L, [&](auto& s) {
    push_tensor(L, s.stress().total());
    return 0;
  });
  return 1;
}

int scene_stress_parts(lua_State* L) {
  visit_scene(L, [&](auto& s) {
    const auto parts = s.stress();
    const std::pair<const char*, decltype(parts.total())> fields[] = {
        {"kinetic", parts.kinetic},       {"pressure", parts.pressure},   {"viscous", parts.viscous},
        {"bodies", parts.bodies},         {"fluid_body", parts.fluid_body}, {"body_body", parts.body_body},
        {"intra_body", parts.intra_body}, {"contacts", parts.contacts},   {"total", parts.total()}};
    lua_createtable(L, 0, static_cast<int>(std::size(fields)));
    for (const auto& [name, tensor] : fields) {
      push_tensor(L, tensor);
      lua_setfield(L, -2, name);
    }
    return 0;
  });
  return 1;
}

int scene_velocity_profile(lua_State* L) {
  lua_Integer nbins = luaL_checkinteger(L, 2);
  if (nbins < 1 || nbins > 1'000'000) throw ScriptError("velocity_profile(nbins): nbins must be in [1, 1e6]");
  auto prof = visit_scene(L, [&](auto& s) { return s.velocity_profile(static_cast<int>(nbins)); });
  lua_createtable(L, static_cast<int>(prof.size()), 0);
  for (size_t k = 0; k < prof.size(); ++k) {
    push_record(L, {{"y", prof[k].first}, {"vx", prof[k].second}});
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
  return 1;
}

int scene_momentum(lua_State* L) {
  visit_scene(L, [&](auto& s) {
    auto p = s.total_momentum();
    push_vector(L, p.data(), static_cast<int>(p.size()));
    return 0;
  });
  return 1;
}

// Everything a report needs to state about the run conditions.
int scene_info(lua_State* L) {
  visit_scene(L, [&](auto& s) {
    const auto l = s.limits();
    auto [lo, hi] = s.density_range();
    const auto& c = s.config();
    push_record(L, {{"dim", static_cast<double>(c.box.size())},
                    {"particles", static_cast<double>(s.size())},
                    {"dx", c.dx},
                    {"h", c.h},
                    {"mass", s.particle_mass()},
                    {"sound_speed", s.sound_speed()},
                    {"reference_speed", s.reference_speed()},
                    {"Mach", s.reference_speed() / s.sound_speed()},
                    {"Re", s.reynolds()},
                    {"dt_acoustic", l.acoustic},
                    {"dt_viscous", l.viscous},
                    {"dt_force", l.force},
                    {"dt", c.dt_safety * l.chosen()},
                    {"rho_min", lo},
                    {"rho_max", hi},
                    {"neighbours", s.mean_neighbours()},
                    {"min_pair_distance", s.min_pair_distance()},
                    {"velocity_noise", s.velocity_noise()},
                    {"fluid_disorder", s.fluid_disorder()},
                    {"viscosity", c.fluid.viscosity},
                    {"density", c.fluid.density},
                    {"shear_rate", c.shear_rate}});
    lua_pushstring(L, to_string(c.kernel));
    lua_setfield(L, -2, "kernel");
    lua_pushstring(L, to_string(c.fluid.viscosity_model));
    lua_setfield(L, -2, "viscosity_model");
    lua_pushstring(L, to_string(c.integrator));
    lua_setfield(L, -2, "integrator");
    return 0;
  });
  return 1;
}


// ---- Rigid bodies: slurry.shape.* and sim:add_body (docs/lua-api.md) ----

const char* kShapeMeta = "slurry.shape";
const char* kBodyMeta = "slurry.body";

// A shape as the script described it; made concrete for the scene's dimension
// by add_body. The implicit shape's function is held in the registry.
struct ShapeSpec {
  std::string kind;
  int dim = 0;
  std::vector<double> center, axes, axis, second_axis, lo, hi;
  int fn_ref = LUA_NOREF;
};

ShapeSpec& check_shape(lua_State* L, int index) {
  auto* p = static_cast<ShapeSpec**>(luaL_testudata(L, index, kShapeMeta));
  if (!p || !*p) {
    throw ScriptError(std::string("add_body: expected a shape from slurry.shape.*, got ") + luaL_typename(L, index));
  }
  return **p;
}

int shape_gc(lua_State* L) {
  auto** p = static_cast<ShapeSpec**>(luaL_checkudata(L, 1, kShapeMeta));
  if (*p) {
    if ((*p)->fn_ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, (*p)->fn_ref);
    delete *p;
    *p = nullptr;
  }
  return 0;
}

void push_shape(lua_State* L, std::unique_ptr<ShapeSpec> spec) {
  auto** ud = static_cast<ShapeSpec**>(lua_newuserdatauv(L, sizeof(ShapeSpec*), 0));
  *ud = spec.release();
  luaL_setmetatable(L, kShapeMeta);
}

// disk / sphere{ d =, center = }
template <int Dim>
int shape_round(lua_State* L) {
  const std::string what = std::string("slurry.shape.") + (Dim == 2 ? "disk" : "sphere");
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_settop(L, 1);
  check_keys(L, 1, round_shape_options(Dim));
  auto spec = std::make_unique<ShapeSpec>();
  spec->kind = Dim == 2 ? "disk" : "sphere";
  spec->dim = Dim;
  const double d = opt_number(L, 1, round_shape_options(Dim), "d");
  spec->axes.assign(Dim, d);
  spec->center = get_number_array(L, 1, "center", what, Dim);
  spec->axis.assign(Dim, 0.0);
  spec->axis[1] = 1.0;
  push_shape(L, std::move(spec));
  return 1;
}

// ellipse / ellipsoid{ axes =, center =, axis =, second_axis = } and
// rectangle / box{ size =, center =, axis =, second_axis = }
template <int Dim, bool Box>
int shape_oriented(lua_State* L) {
  const std::string name = Box ? (Dim == 2 ? "rectangle" : "box") : (Dim == 2 ? "ellipse" : "ellipsoid");
  const std::string what = "slurry.shape." + name;
  const char* size_key = Box ? "size" : "axes";
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_settop(L, 1);
  const OptionTable& opt = oriented_shape_options(Dim, Box);
  check_keys(L, 1, opt);
  auto spec = std::make_unique<ShapeSpec>();
  spec->kind = name;
  spec->dim = Dim;
  spec->axes = get_number_array(L, 1, size_key, what, Dim);
  for (int k = 0; k < Dim; ++k) {
    check_bounds(spec->axes[k], opt.get(size_key), what + "." + size_key + "[" + std::to_string(k + 1) + "]");
  }
  spec->center = get_number_array(L, 1, "center", what, Dim);
  if (has_field(L, 1, "axis")) {
    spec->axis = get_number_array(L, 1, "axis", what, Dim);
    double n = 0;
    for (double a : spec->axis) n += a * a;
    if (!(n > 0)) throw ScriptError(what + ".axis must be a non-zero direction");
  } else {
    spec->axis.assign(Dim, 0.0);
    spec->axis[0] = 1.0;
  }
  if (Dim == 3 && has_field(L, 1, "second_axis")) {
    spec->second_axis = get_number_array(L, 1, "second_axis", what, Dim);
    const auto& a = spec->axis;
    const auto& b = spec->second_axis;
    const double na = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const double nb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    const double cx = a[1] * b[2] - a[2] * b[1], cy = a[2] * b[0] - a[0] * b[2], cz = a[0] * b[1] - a[1] * b[0];
    if (!(std::sqrt(cx * cx + cy * cy + cz * cz) > 1e-9 * na * nb)) {
      throw ScriptError(what + ".second_axis must be a non-zero direction not parallel to axis");
    }
  }
  push_shape(L, std::move(spec));
  return 1;
}

// implicit{ inside = function(x, y[, z]) return bool end, bounds = { {xmin, ymin[, zmin]}, {xmax, ymax[, zmax]} } }
int shape_implicit(lua_State* L) {
  const std::string what = "slurry.shape.implicit";
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_settop(L, 1);
  check_keys(L, 1, implicit_shape_options());
  auto spec = std::make_unique<ShapeSpec>();
  spec->kind = "implicit";
  lua_getfield(L, 1, "bounds");
  if (!lua_istable(L, -1) || luaL_len(L, -1) != 2) {
    throw ScriptError(what + ".bounds: expected { {xmin, ymin[, zmin]}, {xmax, ymax[, zmax]} }");
  }
  lua_geti(L, -1, 1);
  spec->lo = to_number_array(L, -1, what + ".bounds[1]", -1);
  lua_pop(L, 1);
  lua_geti(L, -1, 2);
  spec->hi = to_number_array(L, -1, what + ".bounds[2]", -1);
  lua_pop(L, 2);
  if ((spec->lo.size() != 2 && spec->lo.size() != 3) || spec->hi.size() != spec->lo.size()) {
    throw ScriptError(what + ".bounds: the two corners must both have 2 (2D) or 3 (3D) coordinates");
  }
  spec->dim = static_cast<int>(spec->lo.size());
  for (int k = 0; k < spec->dim; ++k) {
    if (!(spec->hi[k] > spec->lo[k])) {
      throw ScriptError(what + ".bounds: max must exceed min in coordinate " + std::to_string(k + 1));
    }
  }
  lua_getfield(L, 1, "inside");
  if (!lua_isfunction(L, -1)) throw ScriptError(what + ".inside: expected a function(x, y[, z]) returning true inside");
  spec->fn_ref = luaL_ref(L, LUA_REGISTRYINDEX);
  push_shape(L, std::move(spec));
  return 1;
}

template <int D>
Vec<D> to_vec(const std::vector<double>& v) {
  Vec<D> out;
  for (int k = 0; k < D; ++k) out[k] = v[k];
  return out;
}

template <int D>
Shape<D> make_shape(lua_State* L, const ShapeSpec& spec) {
  if (spec.dim != D) {
    std::string hint;
    if (spec.kind == "disk") hint = " (use slurry.shape.sphere)";
    if (spec.kind == "sphere") hint = " (use slurry.shape.disk)";
    if (spec.kind == "ellipse") hint = " (use slurry.shape.ellipsoid)";
    if (spec.kind == "ellipsoid") hint = " (use slurry.shape.ellipse)";
    if (spec.kind == "rectangle") hint = " (use slurry.shape.box)";
    if (spec.kind == "box") hint = " (use slurry.shape.rectangle)";
    throw ScriptError("add_body: slurry.shape." + spec.kind + " is a " + std::to_string(spec.dim) +
                      "D shape; this scene is " + std::to_string(D) + "D" + hint);
  }
  std::optional<Vec<D>> second;
  if (!spec.second_axis.empty()) second = to_vec<D>(spec.second_axis);
  try {
    if (spec.kind == "implicit") {
      const int ref = spec.fn_ref;
      auto inside = [L, ref](const Vec<D>& x) {
        lua_rawgeti(L, LUA_REGISTRYINDEX, ref);
        for (int k = 0; k < D; ++k) lua_pushnumber(L, x[k]);
        if (lua_pcall(L, D, 1, 0) != LUA_OK) {
          std::string msg = lua_tostring(L, -1) ? lua_tostring(L, -1) : "error in slurry.shape.implicit inside";
          lua_pop(L, 1);
          throw LocatedError(msg);
        }
        const bool in = lua_toboolean(L, -1);
        lua_pop(L, 1);
        return in;
      };
      return make_implicit<D>(inside, to_vec<D>(spec.lo), to_vec<D>(spec.hi));
    }
    Shape<D> s = (spec.kind == "rectangle" || spec.kind == "box")
                     ? make_box<D>(to_vec<D>(spec.center), to_vec<D>(spec.axes), to_vec<D>(spec.axis), second)
                     : make_ellipsoid<D>(to_vec<D>(spec.center), to_vec<D>(spec.axes), to_vec<D>(spec.axis), second);
    s.kind = spec.kind;
    return s;
  } catch (const std::invalid_argument& e) {
    throw ScriptError(std::string("slurry.shape.") + spec.kind + ": " + e.what());
  }
}

// sim:add_body(shape [, { density = }]) -> body
int scene_add_body(lua_State* L) {
  check_scene(L);
  study_of(L).enter_compute(L);
  ShapeSpec& spec = check_shape(L, 2);
  std::optional<double> density;
  if (!lua_isnoneornil(L, 3)) {
    if (!lua_istable(L, 3)) throw ScriptError("add_body: options must be a table { density = ... }");
    check_keys(L, 3, add_body_options());
    if (has_field(L, 3, "density")) density = opt_number(L, 3, add_body_options(), "density");
  }
  lua_settop(L, 3);
  std::vector<std::string> warnings;
  size_t index = 0;
  try {
    index = visit_scene(L, [&](auto& s) {
      constexpr int D = std::remove_reference_t<decltype(s)>::dimension;
      if (s.steps() > 0) {
        throw ScriptError("add_body: bodies must be added before the first run (the scene has run " +
                          std::to_string(s.steps()) + " steps)");
      }
      return s.add_body(make_shape<D>(L, spec), density, &warnings);
    });
  } catch (const std::invalid_argument& e) {
    throw ScriptError(std::string("add_body: ") + e.what());
  }
  if (!study_of(L).quiet()) {
    for (const auto& w : warnings) std::cerr << script_where(L) << "warning: " << w << "\n";
  }
  auto* ud = static_cast<lua_Integer*>(lua_newuserdatauv(L, sizeof(lua_Integer), 1));
  *ud = static_cast<lua_Integer>(index);
  lua_pushvalue(L, 1);
  lua_setiuservalue(L, -2, 1);  // the body keeps its scene alive
  luaL_setmetatable(L, kBodyMeta);
  return 1;
}

// Calls f(scene, body index) for the body at stack index 1.
template <class F>
auto visit_body(lua_State* L, F&& f) {
  auto* ud = static_cast<lua_Integer*>(luaL_checkudata(L, 1, kBodyMeta));
  const size_t index = static_cast<size_t>(*ud);
  lua_getiuservalue(L, 1, 1);
  LuaScene& holder = check_scene(L, lua_gettop(L));
  lua_pop(L, 1);
  return std::visit([&](auto& ptr) { return f(*ptr, index); }, holder.scene);
}

template <int D>
void push_angular(lua_State* L, const Angular<D>& w) {
  if constexpr (D == 2) {
    lua_pushnumber(L, w);
  } else {
    push_vector(L, w.data(), 3);
  }
}

int body_position(lua_State* L) {
  visit_body(L, [&](auto& s, size_t b) {
    const auto X = s.body(b).centre();
    push_vector(L, X.data(), static_cast<int>(X.size()));
    return 0;
  });
  return 1;
}
int body_velocity(lua_State* L) {
  visit_body(L, [&](auto& s, size_t b) {
    const auto V = s.body(b).velocity();
    push_vector(L, V.data(), static_cast<int>(V.size()));
    return 0;
  });
  return 1;
}
int body_angular_velocity(lua_State* L) {
  visit_body(L, [&](auto& s, size_t b) {
    constexpr int D = std::remove_reference_t<decltype(s)>::dimension;
    push_angular<D>(L, s.body(b).angular_velocity());
    return 0;
  });
  return 1;
}
int body_orientation_angle(lua_State* L) {
  lua_pushnumber(L, visit_body(L, [](auto& s, size_t b) { return s.body(b).orientation_angle() * 180.0 / std::numbers::pi; }));
  return 1;
}
int body_axis(lua_State* L) {
  visit_body(L, [&](auto& s, size_t b) {
    const auto a = s.body(b).axis();
    push_vector(L, a.data(), static_cast<int>(a.size()));
    return 0;
  });
  return 1;
}
int body_quaternion(lua_State* L) {
  visit_body(L, [&](auto& s, size_t b) {
    const auto q = s.body(b).quaternion();
    const double v[4] = {q.w(), q.x(), q.y(), q.z()};
    static const char* names[] = {"w", "x", "y", "z"};
    lua_createtable(L, 4, 4);
    for (int k = 0; k < 4; ++k) {
      lua_pushnumber(L, v[k]);
      lua_pushvalue(L, -1);
      lua_rawseti(L, -3, k + 1);
      lua_setfield(L, -2, names[k]);
    }
    return 0;
  });
  return 1;
}
int body_force(lua_State* L) {
  visit_body(L, [&](auto& s, size_t b) {
    s.prepare_bodies();
    const auto F = s.body_force(b);
    push_vector(L, F.data(), static_cast<int>(F.size()));
    return 0;
  });
  return 1;
}
int body_torque(lua_State* L) {
  visit_body(L, [&](auto& s, size_t b) {
    constexpr int D = std::remove_reference_t<decltype(s)>::dimension;
    s.prepare_bodies();
    push_angular<D>(L, s.body_torque(b));
    return 0;
  });
  return 1;
}
int body_pressure_torque(lua_State* L) {
  visit_body(L, [&](auto& s, size_t b) {
    constexpr int D = std::remove_reference_t<decltype(s)>::dimension;
    if (!s.body_pressure_torque_available()) {
      throw ScriptError("body:pressure_torque() needs integrator = \"imex\" (the explicit step does not split the "
                        "torque into its pressure and viscous parts)");
    }
    s.prepare_bodies();
    push_angular<D>(L, s.body_pressure_torque(b));
    return 0;
  });
  return 1;
}
int body_particle_count(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(visit_body(L, [](auto& s, size_t b) { return s.body(b).size(); })));
  return 1;
}
int body_stresslet(lua_State* L) {
  visit_body(L, [&](auto& s, size_t b) {
    s.prepare_bodies();
    push_tensor(L, s.body_stresslet(b));
    return 0;
  });
  return 1;
}
// The members' mass-weighted second moments about the centre, sum m_k r_k r_k^T / M (world frame, now):
// what the lattice's cut of the shape is, against the shape's own (an ellipse of full axes a, b has
// a^2 / 16 and b^2 / 16; the members, points, leave out each one's own dx^2 / 12).
int body_member_moments(lua_State* L) {
  visit_body(L, [&](auto& s, size_t b) {
    constexpr int D = std::decay_t<decltype(s)>::dimension;
    const auto& body = s.body(b);
    Mat<D> J = Mat<D>::Zero();
    for (size_t k = 0; k < body.size(); ++k) {
      const Vec<D> r = body.offset(k);
      J += body.member_mass(k) * r * r.transpose();
    }
    push_tensor(L, Mat<D>(J / body.mass()));
    return 0;
  });
  return 1;
}
int body_mass(lua_State* L) {
  lua_pushnumber(L, visit_body(L, [](auto& s, size_t b) { return s.body(b).mass(); }));
  return 1;
}

}  // namespace

void open_scene_api(lua_State* L) {
  luaL_newmetatable(L, kSceneMeta);
  lua_newtable(L);
  set_functions(L, {{"run", protect<scene_run>},
                    {"time", protect<scene_time>},
                    {"steps", protect<scene_steps>},
                    {"dt", protect<scene_dt>},
                    {"particle_count", protect<scene_particle_count>},
                    {"stress", protect<scene_stress>},
                    {"stress_parts", protect<scene_stress_parts>},
                    {"velocity_profile", protect<scene_velocity_profile>},
                    {"kinetic_energy", protect<scene_kinetic_energy>},
                    {"peculiar_kinetic_energy", protect<scene_peculiar_kinetic_energy>},
                    {"momentum", protect<scene_momentum>},
                    {"info", protect<scene_info>},
                    {"add_body", protect<scene_add_body>},
                    {"write_vtu", protect<scene_write_vtu>},
                    {"sample_grid", protect<scene_sample_grid>}});
  lua_setfield(L, -2, "__index");
  lua_pushcfunction(L, scene_gc);
  lua_setfield(L, -2, "__gc");
  lua_pop(L, 1);
  lua_pushcfunction(L, protect<scene_new>);
  lua_setfield(L, -2, "scene");

  luaL_newmetatable(L, kShapeMeta);
  lua_pushcfunction(L, shape_gc);
  lua_setfield(L, -2, "__gc");
  lua_pop(L, 1);
  luaL_newmetatable(L, kBodyMeta);
  lua_newtable(L);
  set_functions(L, {{"position", protect<body_position>},
                    {"velocity", protect<body_velocity>},
                    {"angular_velocity", protect<body_angular_velocity>},
                    {"orientation_angle", protect<body_orientation_angle>},
                    {"axis", protect<body_axis>},
                    {"quaternion", protect<body_quaternion>},
                    {"force", protect<body_force>},
                    {"torque", protect<body_torque>},
                    {"pressure_torque", protect<body_pressure_torque>},
                    {"particle_count", protect<body_particle_count>},
                    {"mass", protect<body_mass>},
                    {"member_moments", protect<body_member_moments>},
                    {"stresslet", protect<body_stresslet>}});
  lua_setfield(L, -2, "__index");
  lua_pop(L, 1);
  lua_newtable(L);
  set_functions(L, {{"disk", protect<shape_round<2>>},
                    {"sphere", protect<shape_round<3>>},
                    {"ellipse", protect<shape_oriented<2, false>>},
                    {"ellipsoid", protect<shape_oriented<3, false>>},
                    {"rectangle", protect<shape_oriented<2, true>>},
                    {"box", protect<shape_oriented<3, true>>},
                    {"implicit", protect<shape_implicit>}});
  lua_setfield(L, -2, "shape");
  open_grid_api(L);
}

}  // namespace slurry::lua
