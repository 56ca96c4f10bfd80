#include "study.hpp"

#include <omp.h>

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <chrono>
#include <optional>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>

#include "json.hpp"
#include "luax.hpp"
#include "options.hpp"
#include "run_control.hpp"
#include "slurry_revision.hpp"

namespace slurry::lua {

namespace {
const char* kStudyKey = "slurry.study";
const char* kHelpStop = "[slurry: parameter listing done]";
const char* kCsvMeta = "slurry.csv_writer";

std::string lua_value_text(lua_State* L, int index) {
  if (lua_type(L, index) == LUA_TBOOLEAN) return lua_toboolean(L, index) ? "true" : "false";
  if (lua_type(L, index) == LUA_TNUMBER && !lua_isinteger(L, index)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", lua_tonumber(L, index));
    return buf;
  }
  std::string s = luaL_tolstring(L, index, nullptr);
  lua_pop(L, 1);
  return s;
}

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

// param(name, default, description [, {min=, max=, above=, choices={...}}])
int lua_param(lua_State* L) { return study_of(L).declare_parameter(L); }

int lua_out_dir(lua_State* L) {
  lua_pushstring(L, study_of(L).out_dir().string().c_str());
  return 1;
}

int lua_output_path(lua_State* L) {
  std::string name = luaL_checkstring(L, 1);
  if (name.empty() || name.find("..") != std::string::npos || name[0] == '/') {
    throw ScriptError("output_path: '" + name + "' must be a relative name inside the output folder");
  }
  auto path = study_of(L).out_dir() / name;
  std::filesystem::create_directories(path.parent_path());
  lua_pushstring(L, path.string().c_str());
  return 1;
}

int lua_log(lua_State* L) {
  if (study_of(L).quiet()) return 0;
  int n = lua_gettop(L);
  std::string line;
  for (int k = 1; k <= n; ++k) {
    line += (k > 1 ? " " : "") + std::string(luaL_tolstring(L, k, nullptr));
    lua_pop(L, 1);
  }
  std::cerr << line << std::endl;
  return 0;
}

// --- CSV writer: rows are flushed as written, so a run that stops early keeps them.
struct CsvWriter {
  std::FILE* file = nullptr;
  int columns = 0;
  std::string path;
  size_t index = 0;        // in Study::csv_files()
  bool continues = false;  // a file of the checkpoint being resumed: silent during the replay
};

void csv_forget(lua_State* L, CsvWriter* w) {
  if (!w->file) return;
  std::fclose(w->file);
  w->file = nullptr;
  auto& files = study_of(L).csv_files();
  if (w->index < files.size()) files[w->index].open = nullptr;
}

int csv_row(lua_State* L) {
  auto* w = static_cast<CsvWriter*>(luaL_checkudata(L, 1, kCsvMeta));
  if (!w->file) throw ScriptError("csv " + w->path + ": row() after close()");
  std::vector<double> values;
  if (lua_istable(L, 2) && lua_gettop(L) == 2) {
    values = to_number_array(L, 2, "csv row", w->columns);
  } else {
    int n = lua_gettop(L) - 1;
    if (n != w->columns) {
      throw ScriptError("csv " + w->path + ": row has " + std::to_string(n) + " values, header has " +
                        std::to_string(w->columns));
    }
    for (int k = 2; k <= n + 1; ++k) values.push_back(luaL_checknumber(L, k));
  }
  Study& study = study_of(L);
  // Replaying before the checkpointed run: this row is already in the file.
  if (w->continues && study.replaying()) return 0;
  for (size_t k = 0; k < values.size(); ++k) {
    std::fprintf(w->file, k ? ",%.10g" : "%.10g", values[k]);
  }
  std::fputc('\n', w->file);
  std::fflush(w->file);
  study.csv_files()[w->index].bytes = static_cast<std::uint64_t>(std::ftell(w->file));
  return 0;
}

int csv_close(lua_State* L) {
  csv_forget(L, static_cast<CsvWriter*>(luaL_checkudata(L, 1, kCsvMeta)));
  return 0;
}

// The userdata's destructor: a placement-new'd C++ object (its path string)
// must be destroyed explicitly when Lua collects it.
int csv_gc(lua_State* L) {
  auto* w = static_cast<CsvWriter*>(luaL_checkudata(L, 1, kCsvMeta));
  csv_forget(L, w);
  w->~CsvWriter();
  return 0;
}

// slurry.csv(name, {"t", "phi_sim", ...}) -> writer with :row(...) and :close()
int lua_csv(lua_State* L) {
  std::string name = luaL_checkstring(L, 1);
  auto header = std::vector<std::string>();
  luaL_checktype(L, 2, LUA_TTABLE);
  lua_Integer n = luaL_len(L, 2);
  if (n < 1) throw ScriptError("csv " + name + ": the header needs at least one column");
  for (lua_Integer k = 1; k <= n; ++k) {
    lua_geti(L, 2, k);
    if (lua_type(L, -1) != LUA_TSTRING) throw ScriptError("csv " + name + ": column names must be strings");
    header.push_back(lua_tostring(L, -1));
    lua_pop(L, 1);
  }
  lua_pushcfunction(L, protect<lua_output_path>);
  lua_pushvalue(L, 1);
  lua_call(L, 1, 1);
  std::string path = lua_tostring(L, -1);
  lua_pop(L, 1);
  auto* w = static_cast<CsvWriter*>(lua_newuserdatauv(L, sizeof(CsvWriter), 0));
  new (w) CsvWriter{};
  luaL_setmetatable(L, kCsvMeta);
  Study& study = study_of(L);
  w->index = study.open_csv(path, w->continues);
  // A file of the checkpoint keeps its rows: opened without truncating it.
  w->file = std::fopen(path.c_str(), w->continues ? "r+" : "w");
  if (!w->file) {
    throw ScriptError(w->continues ? "csv: " + path + " (listed in the checkpoint being resumed) is missing"
                                   : "csv: cannot open " + path + " for writing");
  }
  w->columns = static_cast<int>(n);
  w->path = path;
  study.csv_files()[w->index].open = w->file;
  if (w->continues) return 1;
  for (size_t k = 0; k < header.size(); ++k) std::fprintf(w->file, k ? ",%s" : "%s", header[k].c_str());
  std::fputc('\n', w->file);
  std::fflush(w->file);
  study.csv_files()[w->index].bytes = static_cast<std::uint64_t>(std::ftell(w->file));
  return 1;
}

int message_handler(lua_State* L) {
  if (lua_type(L, 1) != LUA_TSTRING) {
    if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING) return 1;
    lua_pushfstring(L, "%s(error object is a %s value)", script_where(L).c_str(), luaL_typename(L, 1));
  } else {
    lua_pushvalue(L, 1);
  }
  if (std::getenv("SLURRY_TRACEBACK")) luaL_traceback(L, L, lua_tostring(L, -1), 1);
  return 1;
}

std::string now_iso8601() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}
}  // namespace

int lua_result(lua_State* L) {
  Study& s = study_of(L);
  lua_rawgeti(L, LUA_REGISTRYINDEX, s.results_ref_);
  if (lua_type(L, 1) == LUA_TSTRING) {
    lua_pushvalue(L, 2);
    lua_setfield(L, -2, lua_tostring(L, 1));
  } else if (lua_istable(L, 1)) {
    lua_pushnil(L);
    while (lua_next(L, 1) != 0) {
      lua_pushvalue(L, -2);
      lua_insert(L, -2);
      lua_settable(L, -4);
    }
  } else {
    throw ScriptError("slurry.result: expected (name, value) or a table of results");
  }
  return 0;
}

int lua_enter_compute_help(lua_State* L) {
  study_of(L).enter_compute(L);
  return 0;
}

Study& study_of(lua_State* L) {
  lua_getfield(L, LUA_REGISTRYINDEX, kStudyKey);
  auto* s = static_cast<Study*>(lua_touserdata(L, -1));
  lua_pop(L, 1);
  if (!s) throw std::logic_error("no study attached to this Lua state");
  return *s;
}

Study::Study(StudyOptions options) : options_(std::move(options)) {
  out_dir_ = options_.out_dir.empty() ? std::filesystem::path("out") / options_.script.stem()
                                      : options_.out_dir;
  L_ = luaL_newstate();
  if (!L_) throw std::runtime_error("cannot create a Lua state (out of memory)");
  luaL_openlibs(L_);
  lua_pushlightuserdata(L_, this);
  lua_setfield(L_, LUA_REGISTRYINDEX, kStudyKey);

  lua_newtable(L_);
  results_ref_ = luaL_ref(L_, LUA_REGISTRYINDEX);
  lua_newtable(L_);
  params_ref_ = luaL_ref(L_, LUA_REGISTRYINDEX);

  luaL_newmetatable(L_, kCsvMeta);
  lua_newtable(L_);
  set_functions(L_, {{"row", protect<csv_row>}, {"close", protect<csv_close>}});
  lua_setfield(L_, -2, "__index");
  lua_pushcfunction(L_, csv_gc);
  lua_setfield(L_, -2, "__gc");
  lua_pop(L_, 1);

  lua_pushcfunction(L_, protect<lua_param>);
  lua_setglobal(L_, "param");

  lua_newtable(L_);
  set_functions(L_, {{"result", protect<lua_result>},
                     {"out_dir", protect<lua_out_dir>},
                     {"output_path", protect<lua_output_path>},
                     {"csv", protect<lua_csv>},
                     {"log", protect<lua_log>},
                     {"begin_compute", protect<lua_enter_compute_help>}});
  lua_pushstring(L_, SLURRY_VERSION);
  lua_setfield(L_, -2, "version");
  lua_pushstring(L_, SLURRY_GIT_REVISION);
  lua_setfield(L_, -2, "revision");
  open_scene_api(L_);
  open_reference_api(L_);
  open_placement_api(L_);
  lua_setglobal(L_, "slurry");

  // require() finds modules beside the script and slurry's own Lua library.
  std::string dir = options_.script.parent_path().string();
  if (dir.empty()) dir = ".";
  lua_getglobal(L_, "package");
  std::string path = dir + "/?.lua;" + SLURRY_LUA_DIR + "/?.lua;";
  lua_getfield(L_, -1, "path");
  path += lua_tostring(L_, -1);
  lua_pop(L_, 1);
  lua_pushstring(L_, path.c_str());
  lua_setfield(L_, -2, "path");
  lua_pop(L_, 1);
}

Study::~Study() {
  if (L_) lua_close(L_);
}

int Study::declare_parameter(lua_State* L) {
  int nargs = lua_gettop(L);
  if (nargs < 3 || nargs > 4) {
    throw ScriptError("param(name, default, description [, {min=, max=, above=, choices=}]) takes 3 or 4 arguments, got " +
                      std::to_string(nargs));
  }
  if (lua_type(L, 1) != LUA_TSTRING) throw ScriptError("param: the name must be a string");
  std::string name = lua_tostring(L, 1);
  if (!is_identifier(name)) throw ScriptError("param: '" + name + "' is not a valid parameter name");
  for (const auto& p : parameters_) {
    if (p.name == name) throw ScriptError("param: '" + name + "' is declared twice");
  }
  if (lua_type(L, 3) != LUA_TSTRING) throw ScriptError("param '" + name + "': the description must be a string");
  Parameter p;
  p.name = name;
  p.description = lua_tostring(L, 3);
  switch (lua_type(L, 2)) {
    case LUA_TNUMBER: p.type = lua_isinteger(L, 2) ? "integer" : "number"; break;
    case LUA_TSTRING: p.type = "string"; break;
    case LUA_TBOOLEAN: p.type = "boolean"; break;
    default:
      throw ScriptError("param '" + name + "': the default must be a number, string or boolean, got " +
                        luaL_typename(L, 2));
  }
  p.default_text = lua_value_text(L, 2);

  std::optional<double> lo, hi, above;
  std::vector<std::string> choices;
  if (nargs == 4) {
    check_keys(L, 4, "param '" + name + "' options", param_options().keys());
    if (has_field(L, 4, "min")) lo = get_number(L, 4, "min", "param '" + name + "'");
    if (has_field(L, 4, "max")) hi = get_number(L, 4, "max", "param '" + name + "'");
    if (has_field(L, 4, "above")) above = get_number(L, 4, "above", "param '" + name + "'");
    lua_getfield(L, 4, "choices");
    if (!lua_isnil(L, -1)) {
      lua_Integer n = luaL_len(L, -1);
      for (lua_Integer k = 1; k <= n; ++k) {
        lua_geti(L, -1, k);
        choices.push_back(lua_value_text(L, -1));
        lua_pop(L, 1);
      }
    }
    lua_pop(L, 1);
  }

  // The value: the command-line override parsed as the default's type.
  auto it = options_.overrides.find(name);
  if (it != options_.overrides.end()) {
    const std::string& text = it->second;
    p.overridden = true;
    const std::string where = "command-line parameter " + name + "=" + text;
    if (p.type == "number" || p.type == "integer") {
      char* end = nullptr;
      errno = 0;
      double v = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
        throw ScriptError(where + ": not a number (parameter '" + name + "' is a " + p.type + ")");
      }
      if (p.type == "integer") {
        if (v != std::floor(v) || std::fabs(v) > 9e15) throw ScriptError(where + ": not an integer (the script declares " + name + " with the integer default " + p.default_text + "; write the default as " + p.default_text + ".0 to accept any number)");
        lua_pushinteger(L, static_cast<lua_Integer>(v));
      } else {
        lua_pushnumber(L, v);
      }
    } else if (p.type == "boolean") {
      if (text == "true" || text == "1" || text == "yes") {
        lua_pushboolean(L, 1);
      } else if (text == "false" || text == "0" || text == "no") {
        lua_pushboolean(L, 0);
      } else {
        throw ScriptError(where + ": expected true or false");
      }
    } else {
      lua_pushstring(L, text.c_str());
    }
  } else {
    lua_pushvalue(L, 2);
  }
  int value = lua_gettop(L);
  const std::string label = p.overridden ? "parameter " + name + " (from the command line)" : "parameter " + name;
  if (lua_type(L, value) == LUA_TNUMBER) {
    double v = lua_tonumber(L, value);
    const std::string shown = lua_value_text(L, value);
    if (lo && v < *lo) throw ScriptError(label + " = " + shown + " is below its minimum " + format_number(*lo));
    if (hi && v > *hi) throw ScriptError(label + " = " + shown + " is above its maximum " + format_number(*hi));
    if (above && !(v > *above)) {
      throw ScriptError(label + " = " + shown + " must be above " + format_number(*above) + " (" + p.description + ")");
    }
  }
  if (!choices.empty()) {
    std::string v = lua_value_text(L, value);
    if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
      std::string msg = label + " = '" + v + "' is not one of:";
      for (const auto& c : choices) msg += " '" + c + "'";
      throw ScriptError(msg);
    }
  }
  p.value_text = lua_value_text(L, value);
  parameters_.push_back(p);
  lua_rawgeti(L, LUA_REGISTRYINDEX, params_ref_);
  lua_pushvalue(L, value);
  lua_setfield(L, -2, name.c_str());
  lua_pop(L, 1);
  return 1;
}

void Study::check_overrides_declared(lua_State* L) {
  if (overrides_checked_) return;
  overrides_checked_ = true;
  std::vector<std::string> declared;
  for (const auto& p : parameters_) declared.push_back(p.name);
  for (const auto& name : options_.override_order) {
    if (std::find(declared.begin(), declared.end(), name) != declared.end()) continue;
    std::string msg = "parameter '" + name + "' given on the command line is not declared by " +
                      options_.script.string();
    std::string near = closest(name, declared);
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    msg += "; declared parameters:";
    if (declared.empty()) msg += " (none)";
    for (const auto& d : declared) msg += " " + d;
    if (L) throw ScriptError(msg);
    throw LocatedError(options_.script.string() + ": " + msg);
  }
}

void Study::enter_compute(lua_State* L) {
  if (options_.help) {
    help_stop_ = true;
    lua_pushstring(L, kHelpStop);
    lua_error(L);
  }
  check_overrides_declared(L);
}

void Study::print_help() const {
  std::cout << "Parameters of " << options_.script.string() << " (override with name=value):\n";
  if (parameters_.empty()) std::cout << "  (none declared)\n";
  size_t width = 4;
  for (const auto& p : parameters_) width = std::max(width, p.name.size());
  for (const auto& p : parameters_) {
    std::cout << "  " << p.name << std::string(width - p.name.size() + 2, ' ') << p.description
              << "  [" << p.type << ", default " << p.default_text << "]\n";
  }
}

void Study::write_summary(const std::string& status, const std::string& error, double wall_s) {
  std::ostringstream s;
  s << "{\n";
  s << "  \"script\": " << json_quote(options_.script.string()) << ",\n";
  s << "  \"status\": " << json_quote(status) << ",\n";
  if (!error.empty()) s << "  \"error\": " << json_quote(error) << ",\n";
  s << "  \"version\": " << json_quote(SLURRY_VERSION) << ",\n";
  s << "  \"revision\": " << json_quote(SLURRY_GIT_REVISION) << ",\n";
  s << "  \"finished\": " << json_quote(now_iso8601()) << ",\n";
  s << "  \"threads\": " << omp_get_max_threads() << ",\n";
  s << "  \"wall_time_s\": " << json_number(wall_s) << ",\n";
  lua_rawgeti(L_, LUA_REGISTRYINDEX, params_ref_);
  s << "  \"parameters\": " << json_from_lua(L_, -1, 1) << ",\n";
  lua_pop(L_, 1);
  s << "  \"overridden\": [";
  bool first = true;
  for (const auto& p : parameters_) {
    if (!p.overridden) continue;
    s << (first ? "" : ", ") << json_quote(p.name);
    first = false;
  }
  s << "],\n";
  lua_rawgeti(L_, LUA_REGISTRYINDEX, results_ref_);
  s << "  \"results\": " << json_from_lua(L_, -1, 1) << "\n";
  lua_pop(L_, 1);
  s << "}\n";
  // Written to a temporary file and renamed: never a truncated summary.
  auto path = out_dir_ / "summary.json";
  auto tmp = out_dir_ / "summary.json.tmp";
  {
    std::ofstream f(tmp);
    f << s.str();
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

std::string output_key(const std::filesystem::path& path) {
  std::error_code ec;
  auto key = std::filesystem::weakly_canonical(path, ec);
  if (ec) key = std::filesystem::absolute(path).lexically_normal();
  return key.string();
}

size_t Study::open_csv(const std::string& file, bool& continues) {
  const std::string path = output_key(file);
  continues = false;
  if (replaying()) {
    for (const auto& f : resume_->csv) {
      if (f.path == path) continues = true;
    }
  }
  for (size_t k = 0; k < csv_files_.size(); ++k) {
    if (csv_files_[k].path == path) {
      csv_files_[k].bytes = 0;
      return k;
    }
  }
  csv_files_.push_back({path, 0, nullptr});
  if (continues) {
    for (const auto& f : resume_->csv) {
      if (f.path == path) csv_files_.back().bytes = f.bytes;
    }
  }
  return csv_files_.size() - 1;
}

namespace {
std::string parameter_list(const std::vector<std::pair<std::string, std::string>>& p) {
  std::string s;
  for (const auto& [name, value] : p) s += (s.empty() ? "" : " ") + name + "=" + value;
  return s.empty() ? "(none)" : s;
}

std::uint64_t file_hash(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream all;
  all << f.rdbuf();
  return fnv1a(all.str());
}
}  // namespace

void Study::save_study_state(StateWriter& w, long run_index, const std::string& lua_state) const {
  w.put(std::string("slurry-study"));
  w.put(script_identity_);
  w.put(script_hash_);
  w.put<std::uint64_t>(options_.override_order.size());
  for (const auto& name : options_.override_order) {
    w.put(name);
    w.put(options_.overrides.at(name));
  }
  w.put(std::filesystem::weakly_canonical(out_dir_).string());
  w.put<std::uint64_t>(parameters_.size());
  for (const auto& p : parameters_) {
    w.put(p.name);
    w.put(p.value_text);
  }
  w.put<std::int64_t>(run_index);
  w.put<std::uint64_t>(csv_files_.size());
  for (const auto& f : csv_files_) {
    w.put(f.path);
    w.put(f.bytes);
  }
  w.put<std::uint64_t>(snapshots_.size());
  for (const auto& [prefix, series] : snapshots_) {
    w.put(prefix);
    for (const auto* part : {&series.particles, &series.bodies}) {
      w.put<std::uint64_t>(part->size());
      for (const auto& e : *part) {
        w.put(e.time);
        w.put(e.file);
      }
    }
  }
  w.put(lua_state);
}

// --resume: the checkpoint must come from this script, run with these
// parameters (the run is replayed from the top, so anything else would
// silently continue a different study).
void Study::load_resume() {
  auto rs = std::make_unique<ResumeState>();
  rs->file = options_.resume;
  std::string payload;
  rs->header = read_checkpoint_file(rs->file, payload);
  StateReader r(payload, rs->file.string());
  if (r.get_string("study section") != "slurry-study") r.fail("no study section (not written by slurry run)");
  const std::string script = r.get_string("script");
  const auto hash = r.get<std::uint64_t>("script hash");
  std::vector<std::pair<std::string, std::string>> saved_overrides, given;
  for (auto n = r.get<std::uint64_t>("parameters"); n > 0; --n) {
    std::string name = r.get_string("parameter name");
    saved_overrides.emplace_back(name, r.get_string("parameter value"));
  }
  const std::string out = r.get_string("output folder");
  for (auto n = r.get<std::uint64_t>("declared parameters"); n > 0; --n) {
    std::string name = r.get_string("parameter name");
    rs->parameters.emplace_back(name, r.get_string("parameter value"));
  }
  rs->run_index = r.get<std::int64_t>("run index");
  for (auto n = r.get<std::uint64_t>("csv files"); n > 0; --n) {
    CsvFile f;
    // Checkpoints before the output keys named a file as the run wrote it
    // (relative to the working directory it ran in): taken as relative to this one.
    f.path = output_key(r.get_string("csv path"));
    f.bytes = r.get<std::uint64_t>("csv length");
    rs->csv.push_back(f);
  }
  for (auto n = r.get<std::uint64_t>("snapshot series"); n > 0; --n) {
    SnapshotSeries series;
    const std::string prefix = r.get_string("snapshot prefix");
    for (auto* part : {&series.particles, &series.bodies}) {
      for (auto m = r.get<std::uint64_t>("snapshots"); m > 0; --m) {
        vtk::SeriesEntry e;
        e.time = r.get<double>("snapshot time");
        e.file = r.get_string("snapshot file");
        part->push_back(e);
      }
    }
    rs->snapshots[output_key(prefix)] = series;
  }
  rs->lua_state = r.get_string("Lua state");
  rs->run_state = r.rest();

  const std::string where = "--resume " + rs->file.string() + ": ";
  if (script != script_identity_) {
    throw CheckpointError(where + "the checkpoint belongs to " + script + ", not " + script_identity_);
  }
  if (hash != script_hash_) {
    throw CheckpointError(where + script + " has changed since the checkpoint was written (a resumed run "
                          "re-executes the script, so it must be the same)");
  }
  for (const auto& name : options_.override_order) given.emplace_back(name, options_.overrides.at(name));
  auto sorted = [](auto v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  if (sorted(given) != sorted(saved_overrides)) {
    throw CheckpointError(where + "the checkpoint was written with the parameters " +
                          parameter_list(saved_overrides) + ", this command gives " + parameter_list(given) +
                          "; resume with the same parameters");
  }
  const auto here = std::filesystem::weakly_canonical(out_dir_).string();
  if (options_.out_dir.empty()) {
    out_dir_ = out;  // the run's own folder, wherever it was
  } else if (here != out) {
    throw CheckpointError(where + "the checkpoint's output folder is " + out + ", not " + here +
                          " (leave out --out, or give that folder)");
  }
  resume_ = std::move(rs);
}

void Study::finish_restore(lua_State* L) {
  const auto& saved = resume_->parameters;
  std::vector<std::pair<std::string, std::string>> now;
  for (const auto& p : parameters_) now.emplace_back(p.name, p.value_text);
  if (now != saved) {
    throw ScriptError("--resume " + resume_->file.string() + ": the script's parameters at this run are " +
                      parameter_list(now) + ", the checkpoint's " + parameter_list(saved));
  }
  (void)L;
  // Rows past the checkpoint (written before the run was killed) are cut off;
  // from here on the rows are those the uninterrupted run wrote.
  for (const auto& f : resume_->csv) {
    std::error_code ec;
    std::filesystem::resize_file(f.path, f.bytes, ec);
    if (ec) throw ScriptError("--resume: cannot cut " + f.path + " back to its checkpointed length: " + ec.message());
    for (auto& mine : csv_files_) {
      if (mine.path != f.path) continue;
      mine.bytes = f.bytes;
      if (mine.open) std::fseek(mine.open, 0, SEEK_END);
    }
  }
  snapshots_ = resume_->snapshots;
  restored_ = true;
}

int Study::run() {
  if (!std::filesystem::exists(options_.script)) {
    std::cerr << options_.script.string() << ": no such script\n";
    return 2;
  }
  script_identity_ = std::filesystem::weakly_canonical(options_.script).string();
  script_hash_ = file_hash(options_.script);
  if (!options_.resume.empty() && !options_.help) {
    try {
      load_resume();
    } catch (const CheckpointError& e) {
      std::cerr << "slurry: " << e.what() << "\n";
      return 2;
    }
  }
  if (!options_.help) std::filesystem::create_directories(out_dir_);
  const auto start = std::chrono::steady_clock::now();
  lua_pushcfunction(L_, message_handler);
  int handler = lua_gettop(L_);
  std::string error;
  int rc = luaL_loadfilex(L_, options_.script.string().c_str(), "t");
  if (rc != LUA_OK) {
    error = lua_tostring(L_, -1);
  } else {
    rc = lua_pcall(L_, 0, 0, handler);
    if (rc != LUA_OK) error = lua_type(L_, -1) == LUA_TSTRING ? lua_tostring(L_, -1) : "error";
  }
  if (options_.help && (help_stop_ || rc == LUA_OK)) {
    print_help();
    return 0;
  }
  if (rc == LUA_OK) {
    try {
      check_overrides_declared(nullptr);
    } catch (const std::exception& e) {
      error = e.what();
      rc = LUA_ERRRUN;
    }
  }
  if (rc == LUA_OK && interrupted_) {
    error = options_.script.string() + ": interrupted by " + signal_name(interrupted_) +
            " (the script caught the interrupted run's error and ended without starting another run)";
    rc = LUA_ERRRUN;
  }
  if (rc == LUA_OK && replaying()) {
    error = options_.script.string() + ": --resume " + resume_->file.string() + ": the script ended before sim:run call " +
            std::to_string(resume_->run_index) + " (the one checkpointed); it made " + std::to_string(run_calls_);
    rc = LUA_ERRRUN;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  try {
    write_summary(rc == LUA_OK ? "ok" : interrupted_ ? "interrupted" : "error", error, wall);
  } catch (const std::exception& e) {
    std::cerr << "slurry: " << e.what() << "\n";
    return 1;
  }
  if (rc != LUA_OK) {
    std::cerr << error << "\n";
    return interrupted_ ? 128 + interrupted_ : 1;
  }
  if (!options_.quiet) std::cerr << "slurry: results in " << (out_dir_ / "summary.json").string() << "\n";
  return 0;
}

}  // namespace slurry::lua
