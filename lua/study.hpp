// A study: one Lua script run with its declared parameters, command-line
// overrides, output folder and the results that go into summary.json.
#pragma once

#include <lua.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "slurry/checkpoint.hpp"
#include "slurry/vtk.hpp"

namespace slurry::lua {

struct StudyOptions {
  std::filesystem::path script;
  std::filesystem::path out_dir;            // empty: out/<script stem>/
  std::map<std::string, std::string> overrides;  // name=value from the command line
  std::vector<std::string> override_order;
  bool help = false;     // list the script's parameters instead of running it
  bool quiet = false;    // no progress or log lines on stderr
  std::string resume;    // checkpoint to resume from (--resume)
};

// A CSV file the study opened, with its length so far (checkpoints record it).
struct CsvFile {
  std::string path;  // output_key of the file
  std::uint64_t bytes = 0;
  std::FILE* open = nullptr;  // the writer's handle while it is open (not owned)
};

// How a checkpoint names an output file or snapshot series: the absolute,
// normalised path (std::filesystem::weakly_canonical). The run writes its
// files at paths under the output folder as given (--out, often relative),
// and a resumed run under the checkpoint's folder (absolute): only the
// resolved paths say which are the same file.
std::string output_key(const std::filesystem::path& path);

// A snapshot time series (one per snapshots.path): the entries of its .pvd files.
struct SnapshotSeries {
  std::vector<vtk::SeriesEntry> particles, bodies;
};

// What a checkpoint holds besides the scene (bind_scene.cpp writes the rest).
struct ResumeState {
  std::filesystem::path file;
  CheckpointHeader header;
  long run_index = 0;  // the sim:run call (1-based, in script order) that was in progress
  std::vector<std::pair<std::string, std::string>> parameters;  // declared name, value
  std::vector<CsvFile> csv;
  std::map<std::string, SnapshotSeries> snapshots;
  std::string lua_state;  // on_sample's upvalues (run_control.hpp)
  std::string run_state;  // RunProgress, snapshot count, Scene state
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

  // --- Checkpoints and resume (issue 9) ---
  // The index of a sim:run call, counted from 1 in the order the script makes them.
  long next_run_index() { return ++run_calls_; }
  // Resuming and the checkpointed run not reached yet: the script is being
  // replayed, its CSV rows (already in the files) are not written again.
  bool replaying() const { return resume_ && !restored_; }
  // The resume state when `run_index` is the checkpointed run of a replay.
  const ResumeState* resume_for(long run_index) const {
    return replaying() && resume_->run_index == run_index ? resume_.get() : nullptr;
  }
  // After the scene is restored: parameters checked, CSV files cut back to
  // their checkpointed lengths, snapshot series restored; rows are written again.
  void finish_restore(lua_State* L);
  // The study part of a checkpoint payload.
  void save_study_state(StateWriter& w, long run_index, const std::string& lua_state) const;
  std::map<std::string, SnapshotSeries>& snapshot_series() { return snapshots_; }
  std::vector<CsvFile>& csv_files() { return csv_files_; }
  // A CSV being opened: its registry index, and whether it continues a file
  // recorded in the checkpoint (opened without truncation, no header).
  size_t open_csv(const std::string& path, bool& continues);
  // A signal stopped the run (exit status 128 + signo, summary "interrupted").
  void set_interrupted(int signo) { interrupted_ = signo; }
  // The signal that stopped a run, if any (0: none). It stays set: a script
  // that catches the interrupted run's error (pcall) starts no further run.
  int interrupted() const { return interrupted_; }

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
  long run_calls_ = 0;
  std::unique_ptr<ResumeState> resume_;
  bool restored_ = false;
  int interrupted_ = 0;
  std::vector<CsvFile> csv_files_;
  std::map<std::string, SnapshotSeries> snapshots_;
  std::string script_identity_;  // canonical path of the script
  std::uint64_t script_hash_ = 0;
  void load_resume();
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
