// What sim:run does between steps besides on_sample (issue 9): progress on
// stderr, signal handling, and the Lua side of checkpoints (the upvalues of
// on_sample, which hold the study's accumulators).
#pragma once

#include <lua.hpp>

#include <chrono>
#include <functional>
#include <string>

#include "slurry/scene.hpp"

namespace slurry::lua {

// SIGINT and SIGTERM during a run set a flag, read between steps (the
// handler does nothing else); a second signal kills the process as usual
// (SA_RESETHAND). The previous handlers are back when the guard ends.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  // The signal received since the guard started (0: none).
  static int pending();
};
const char* signal_name(int signo);

// A progress line on stderr: on a terminal rewritten in place (\r) at most 4
// times a second; otherwise a plain line every `log_interval_s` of wall time
// (SLURRY_PROGRESS_SECONDS overrides the default 20 s). Silent when quiet.
// Besides the session's mean pace it gives the pace since the last line (a
// long run's step cost can drift) and, for imex, the solver's operator
// applications per step since then (`applications`: the run's total so far).
class ProgressLine {
 public:
  ProgressLine(bool quiet, double t_start, double t_end);
  // `note`, called only when a line is due: what else the line says (the
  // step and the limit that sets it).
  void update(double t, long steps, long applications = 0, const std::function<std::string()>& note = {});
  void finish();  // ends the terminal line

 private:
  using Clock = std::chrono::steady_clock;
  bool quiet_, tty_;
  double t_start_, t_end_, interval_, t_session_ = 0;
  long steps_start_ = -1, steps_last_ = 0, applications_last_ = 0;
  Clock::time_point start_, last_;
  bool shown_ = false;
  std::string text(double t, long steps, long applications, const std::string& note) const;
};

// The Lua state a run's continuation needs: the upvalues of on_sample (and
// of the Lua functions among them, recursively; not _ENV) that hold plain
// data: nil, booleans, numbers (integer or float, bit for bit), strings and
// tables of these. Functions, userdata and the scene are skipped (a replay
// recreates them). Tables are restored in place, so other references to them
// see the restored contents; their non-plain entries stay as they are.
std::string capture_upvalues(lua_State* L, int fn);
void restore_upvalues(lua_State* L, int fn, const std::string& blob, const std::string& source);

}  // namespace slurry::lua
