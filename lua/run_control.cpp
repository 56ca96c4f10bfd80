#include "run_control.hpp"

#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <set>
#include <vector>

#include "luax.hpp"
#include "slurry/checkpoint.hpp"

namespace slurry::lua {

namespace {
// The one piece of process-wide state: a signal handler can reach nothing
// else. Written only by the handler, read between steps.
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int signo) { g_signal = signo; }

struct sigaction g_old_int, g_old_term;
int g_guards = 0;  // nested runs (a run inside on_sample of another) share one installation
}  // namespace

InterruptGuard::InterruptGuard() {
  if (g_guards++ > 0) return;
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // a second Ctrl-C kills at once
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

InterruptGuard::~InterruptGuard() {
  if (--g_guards > 0) return;
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
}

int InterruptGuard::pending() { return g_signal; }

const char* signal_name(int signo) {
  return signo == SIGINT ? "SIGINT" : signo == SIGTERM ? "SIGTERM" : "a signal";
}

// --- progress ---

ProgressLine::ProgressLine(bool quiet, double t_start, double t_end)
    : quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1), t_start_(t_start), t_end_(t_end) {
  interval_ = tty_ ? 0.25 : 20.0;
  if (const char* e = std::getenv("SLURRY_PROGRESS_SECONDS")) interval_ = std::atof(e);
  start_ = last_ = Clock::now();
}

std::string ProgressLine::text(double t, long steps, long applications, const std::string& note) const {
  const auto now = Clock::now();
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double done = (t - t_start_) / (t_end_ - t_start_);
  const double rate = wall > 0 ? (steps - steps_start_) / wall : 0;
  char eta[32] = "?";
  // From this session's pace (a resumed run's earlier sessions are not timed here).
  if (t > t_session_ && wall > 0) {
    const long s = std::lround(wall * (t_end_ - t) / (t - t_session_));
    std::snprintf(eta, sizeof eta, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  }
  // Since the last line: seconds per step, and the solver's applications per step.
  char recent[96] = "";
  const long new_steps = steps - steps_last_;
  if (new_steps > 0) {
    const double since = std::chrono::duration<double>(now - last_).count();
    if (applications > applications_last_) {
      std::snprintf(recent, sizeof recent, "  (last %ld: %.3g s/step, %.1f applications/step)", new_steps,
                    since / new_steps, static_cast<double>(applications - applications_last_) / new_steps);
    } else {
      std::snprintf(recent, sizeof recent, "  (last %ld: %.3g s/step)", new_steps, since / new_steps);
    }
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "run %5.1f%%  t = %.4g of %.4g s  step %ld  %.3g steps/s  ETA %s%s",
                100 * done, t, t_end_, steps, rate, eta, recent);
  return note.empty() ? std::string(buf) : std::string(buf) + "  " + note;
}

void ProgressLine::update(double t, long steps, long applications, const std::function<std::string()>& note) {
  if (quiet_) return;
  if (steps_start_ < 0) {
    steps_start_ = steps_last_ = steps - 1;
    applications_last_ = applications;
    t_session_ = t;
  }
  const auto now = Clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_) return;
  const std::string line = text(t, steps, applications, note ? note() : std::string());
  last_ = now;
  steps_last_ = steps;
  applications_last_ = applications;
  if (tty_) {
    std::cerr << "\r" << line << "\033[K" << std::flush;  // \033[K: clear the rest of the line
  } else {
    std::cerr << "slurry: " << line << "\n" << std::flush;
  }
  shown_ = true;
}

void ProgressLine::finish() {
  if (!quiet_ && tty_ && shown_) std::cerr << "\r\033[K" << std::flush;
}

// --- Lua state ---

namespace {
enum Tag : std::uint8_t { kNil, kFalse, kTrue, kInteger, kFloat, kString, kTable, kTableRef, kSkip };

bool plain_key(lua_State* L, int i) {
  const int t = lua_type(L, i);
  return t == LUA_TBOOLEAN || t == LUA_TNUMBER || t == LUA_TSTRING;
}
bool plain_value(lua_State* L, int i) {
  const int t = lua_type(L, i);
  return t == LUA_TNIL || plain_key(L, i) || t == LUA_TTABLE;
}

void encode(lua_State* L, int i, StateWriter& w, std::map<const void*, std::uint32_t>& tables) {
  i = lua_absindex(L, i);
  switch (lua_type(L, i)) {
    case LUA_TNIL: w.put(kNil); return;
    case LUA_TBOOLEAN: w.put(lua_toboolean(L, i) ? kTrue : kFalse); return;
    case LUA_TNUMBER:
      if (lua_isinteger(L, i)) {
        w.put(kInteger);
        w.put<std::int64_t>(lua_tointeger(L, i));
      } else {
        w.put(kFloat);
        w.put<double>(lua_tonumber(L, i));
      }
      return;
    case LUA_TSTRING: {
      size_t n = 0;
      const char* s = lua_tolstring(L, i, &n);
      w.put(kString);
      w.put(std::string(s, n));
      return;
    }
    case LUA_TTABLE: {
      const void* id = lua_topointer(L, i);
      if (auto it = tables.find(id); it != tables.end()) {
        w.put(kTableRef);
        w.put(it->second);
        return;
      }
      const auto index = static_cast<std::uint32_t>(tables.size());
      tables[id] = index;
      w.put(kTable);
      // The sequence first, in order, then the other plain entries.
      const lua_Integer n = static_cast<lua_Integer>(lua_rawlen(L, i));
      for (lua_Integer k = 1; k <= n; ++k) {
        lua_rawgeti(L, i, k);
        if (plain_value(L, -1)) {
          w.put<std::uint8_t>(1);
          lua_pushinteger(L, k);
          encode(L, -1, w, tables);
          lua_pop(L, 1);
          encode(L, -1, w, tables);
        }
        lua_pop(L, 1);
      }
      lua_pushnil(L);
      while (lua_next(L, i) != 0) {
        const bool in_sequence = lua_isinteger(L, -2) && lua_tointeger(L, -2) >= 1 && lua_tointeger(L, -2) <= n;
        if (!in_sequence && plain_key(L, -2) && plain_value(L, -1)) {
          w.put<std::uint8_t>(1);
          encode(L, -2, w, tables);
          encode(L, -1, w, tables);
        }
        lua_pop(L, 1);
      }
      w.put<std::uint8_t>(0);
      return;
    }
    default: w.put(kSkip); return;
  }
}

// Pushes the decoded value. `target` (0: none) is the value it replaces: a
// table there is refilled in place. kSkip pushes the target itself. `tables`
// holds registry references to the tables decoded so far (for kTableRef).
void decode(lua_State* L, StateReader& r, int target, std::vector<int>& tables) {
  const auto tag = r.get<std::uint8_t>("Lua value");
  switch (tag) {
    case kNil: lua_pushnil(L); return;
    case kFalse: lua_pushboolean(L, 0); return;
    case kTrue: lua_pushboolean(L, 1); return;
    case kInteger: lua_pushinteger(L, static_cast<lua_Integer>(r.get<std::int64_t>("Lua integer"))); return;
    case kFloat: lua_pushnumber(L, r.get<double>("Lua number")); return;
    case kString: {
      const std::string s = r.get_string("Lua string");
      lua_pushlstring(L, s.data(), s.size());
      return;
    }
    case kTableRef: {
      const auto index = r.get<std::uint32_t>("Lua table reference");
      if (index >= tables.size()) r.fail("corrupt Lua state");
      lua_rawgeti(L, LUA_REGISTRYINDEX, tables[index]);
      return;
    }
    case kSkip:
      if (target) {
        lua_pushvalue(L, target);
      } else {
        lua_pushnil(L);
      }
      return;
    case kTable: {
      if (target && lua_type(L, target) == LUA_TTABLE) {
        lua_pushvalue(L, target);
        // Clear the plain entries; the saved ones replace them. Nested
        // tables stay, to be refilled in place in turn.
        std::vector<int> keys;
        const int t = lua_gettop(L);
        lua_pushnil(L);
        while (lua_next(L, t) != 0) {
          if (plain_key(L, -2) && plain_value(L, -1) && !lua_istable(L, -1)) {
            lua_pushvalue(L, -2);
            keys.push_back(luaL_ref(L, LUA_REGISTRYINDEX));
          }
          lua_pop(L, 1);
        }
        for (int ref : keys) {
          lua_rawgeti(L, LUA_REGISTRYINDEX, ref);
          lua_pushnil(L);
          lua_rawset(L, t);
          luaL_unref(L, LUA_REGISTRYINDEX, ref);
        }
      } else {
        lua_newtable(L);
      }
      const int t = lua_gettop(L);
      lua_pushvalue(L, t);
      tables.push_back(luaL_ref(L, LUA_REGISTRYINDEX));
      while (r.get<std::uint8_t>("Lua table entry") == 1) {
        decode(L, r, 0, tables);  // key
        lua_pushvalue(L, -1);
        lua_rawget(L, t);
        const int old = lua_gettop(L);
        decode(L, r, old, tables);  // value (in place into a table already there)
        lua_remove(L, old);
        lua_rawset(L, t);
      }
      return;
    }
    default: r.fail("corrupt Lua state (tag " + std::to_string(tag) + ")");
  }
}

// Calls visit(fn, index, name) for each upvalue of the Lua function at `fn`
// and, recursively, of the Lua functions among them, each shared upvalue
// once, in a fixed order; the upvalue's value is on top of the stack during
// the call (visit must leave the stack as it found it).
template <class F>
void for_each_upvalue(lua_State* L, int fn, std::set<const void*>& seen, std::set<const void*>& fns, F&& visit) {
  fn = lua_absindex(L, fn);
  if (!lua_isfunction(L, fn) || lua_iscfunction(L, fn)) return;
  if (!fns.insert(lua_topointer(L, fn)).second) return;
  for (int i = 1;; ++i) {
    const char* name = lua_getupvalue(L, fn, i);
    if (!name) break;
    const void* id = lua_upvalueid(L, fn, i);
    if (std::strcmp(name, "_ENV") == 0 || !seen.insert(id).second) {
      lua_pop(L, 1);
      continue;
    }
    visit(fn, i, name);
    if (lua_isfunction(L, -1)) for_each_upvalue(L, -1, seen, fns, visit);
    lua_pop(L, 1);
  }
}
}  // namespace

std::string capture_upvalues(lua_State* L, int fn) {
  StateWriter w;
  std::map<const void*, std::uint32_t> tables;
  std::set<const void*> seen, fns;
  for_each_upvalue(L, fn, seen, fns, [&](int, int, const char* name) {
    w.put<std::uint8_t>(1);
    w.put(std::string(name));
    if (lua_isfunction(L, -1)) {
      w.put(kSkip);
    } else {
      encode(L, -1, w, tables);
    }
  });
  w.put<std::uint8_t>(0);
  return w.bytes();
}

void restore_upvalues(lua_State* L, int fn, const std::string& blob, const std::string& source) {
  StateReader r(blob, source);
  std::vector<int> tables;
  std::set<const void*> seen, fns;
  const int base = lua_gettop(L);
  fn = lua_absindex(L, fn);
  // Upvalues are set after the traversal (setting one while walking would
  // change what the walk visits).
  struct Pending {
    int fn_ref, index, value_ref;
  };
  std::vector<Pending> pending;
  for_each_upvalue(L, fn, seen, fns, [&](int f, int i, const char* name) {
    if (r.get<std::uint8_t>("Lua upvalue") != 1 || r.get_string("Lua upvalue name") != name) {
      r.fail("on_sample's variables differ from the checkpointed run's (upvalue '" + std::string(name) + "')");
    }
    const int current = lua_gettop(L);
    decode(L, r, current, tables);
    const int value_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    lua_pushvalue(L, f);
    pending.push_back({luaL_ref(L, LUA_REGISTRYINDEX), i, value_ref});
  });
  if (r.get<std::uint8_t>("Lua upvalue") != 0) r.fail("on_sample's variables differ from the checkpointed run's");
  for (const auto& p : pending) {
    lua_rawgeti(L, LUA_REGISTRYINDEX, p.fn_ref);
    lua_rawgeti(L, LUA_REGISTRYINDEX, p.value_ref);
    lua_setupvalue(L, -2, p.index);
    lua_pop(L, 1);
    luaL_unref(L, LUA_REGISTRYINDEX, p.fn_ref);
    luaL_unref(L, LUA_REGISTRYINDEX, p.value_ref);
  }
  for (int ref : tables) luaL_unref(L, LUA_REGISTRYINDEX, ref);
  lua_settop(L, base);
}

}  // namespace slurry::lua
