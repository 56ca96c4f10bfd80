// A study: one Lua script run with its declared parameters, command-line
// overrides, output folder and the results that go into summary.json.
#pragma once

#include <lua.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace slurry::lua {

struct StudyOptions {
  std::filesystem::path script;
  std::filesystem::path out_dir;            // empty: out/<script stem>/
  std::map<std::string, std::string> overrides;  // name=value from the command line
  std::vector<std::string> override_order;
  bool help = false;     // list the script's parameters instead of running it
  bool quiet = false;    // no progress or log lines on stderr
  std::string resume;    // checkpoint to resume from (reserved)
};

struct Parameter {
  std::string name;
  std::string type;  // "number", "integer", "string", "boolean"
  std::string default_text;
  std::string value_text;
  std::string description;
  bool overridden = false;
};

class Study {
 public:
  explicit Study(StudyOptions options);
  ~Study();
  Study(const Study&) = delete;
  Study& operator=(const Study&) = delete;

  // Runs the script; returns the process exit code (0 on success).
  int run();

  // Called by every API function that starts real work: checks that every
  // command-line parameter was declared, and in --help mode stops the script.
  void enter_compute(lua_State* L);

  const StudyOptions& options() const { return options_; }
  const std::filesystem::path& out_dir() const { return out_dir_; }
  bool quiet() const { return options_.quiet; }
  lua_State* state() const { return L_; }

  // Lua API bodies (registered by the constructor).
  int declare_parameter(lua_State* L);
  void check_overrides_declared(lua_State* L);
  void write_summary(const std::string& status, const std::string& error, double wall_s);
  void print_help() const;

 private:
  StudyOptions options_;
  std::filesystem::path out_dir_;
  lua_State* L_ = nullptr;
  std::vector<Parameter> parameters_;
  bool overrides_checked_ = false;
  bool help_stop_ = false;
  int results_ref_ = LUA_NOREF;
  int params_ref_ = LUA_NOREF;
  friend int lua_result(lua_State* L);
  friend int lua_enter_compute_help(lua_State* L);
};

// The study running in this Lua state.
Study& study_of(lua_State* L);

// Registration of the API parts, each adding to the `slurry` table on top of the stack.
void open_scene_api(lua_State* L);
void open_reference_api(lua_State* L);
void open_placement_api(lua_State* L);

}  // namespace slurry::lua
