#include "luax.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace slurry::lua {

namespace {
bool is_internal_source(const char* source) {
  // slurry's own embedded chunks are named "=[slurry ...]".
  return source == nullptr || std::string_view(source).starts_with("=[slurry");
}

}  // namespace

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string script_where(lua_State* L) {
  lua_Debug ar;
  for (int level = 1; lua_getstack(L, level, &ar); ++level) {
    lua_getinfo(L, "Sl", &ar);
    if (ar.currentline > 0 && !is_internal_source(ar.source)) {
      return std::string(ar.short_src) + ":" + std::to_string(ar.currentline) + ": ";
    }
  }
  return "";
}

void raise(lua_State* L, const std::string& message) {
  std::string full = script_where(L) + message;
  lua_pushlstring(L, full.data(), full.size());
  lua_error(L);
  throw std::logic_error("unreachable: lua_error returned");  // lua_error does not return
}

std::string closest(std::string_view word, const std::vector<std::string>& choices) {
  std::string best;
  size_t best_d = static_cast<size_t>(-1);
  for (const auto& c : choices) {
    std::vector<size_t> prev(c.size() + 1), cur(c.size() + 1);
    for (size_t j = 0; j <= c.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= word.size(); ++i) {
      cur[0] = i;
      for (size_t j = 1; j <= c.size(); ++j) {
        size_t sub = prev[j - 1] + (word[i - 1] == c[j - 1] ? 0 : 1);
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
      }
      std::swap(prev, cur);
    }
    if (prev[c.size()] < best_d) {
      best_d = prev[c.size()];
      best = c;
    }
  }
  // Only suggest when reasonably close (at most a third of the word wrong).
  if (best_d > std::max<size_t>(2, word.size() / 3)) return "";
  return best;
}

void check_keys(lua_State* L, int index, const std::string& what,
                const std::vector<std::string>& allowed) {
  index = lua_absindex(L, index);
  if (!lua_istable(L, index)) throw ScriptError(what + ": expected a table");
  lua_pushnil(L);
  while (lua_next(L, index) != 0) {
    lua_pop(L, 1);  // value
    if (lua_type(L, -1) != LUA_TSTRING) {
      lua_pop(L, 1);
      throw ScriptError(what + ": unexpected positional (non-name) entry; options are given as name = value");
    }
    std::string key = lua_tostring(L, -1);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      lua_pop(L, 1);
      std::string msg = "unknown key '" + key + "' in " + what;
      std::string near = closest(key, allowed);
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      msg += "; valid keys:";
      for (const auto& a : allowed) msg += " " + a;
      throw ScriptError(msg);
    }
  }
}

bool has_field(lua_State* L, int index, const char* key) {
  lua_getfield(L, index, key);
  bool present = !lua_isnil(L, -1);
  lua_pop(L, 1);
  return present;
}

namespace {
[[noreturn]] void type_error(lua_State* L, const std::string& name, const char* expected) {
  std::string got = luaL_typename(L, -1);
  lua_pop(L, 1);
  throw ScriptError(name + ": expected " + expected + ", got " + got);
}
}  // namespace

double get_number(lua_State* L, int index, const char* key, const std::string& what,
                  std::optional<double> fallback) {
  const std::string name = what + "." + key;
  lua_getfield(L, index, key);
  if (lua_isnil(L, -1)) {
    lua_pop(L, 1);
    if (fallback) return *fallback;
    throw ScriptError(name + " is required");
  }
  if (lua_type(L, -1) != LUA_TNUMBER) type_error(L, name, "a number");
  double v = lua_tonumber(L, -1);
  lua_pop(L, 1);
  if (!std::isfinite(v)) throw ScriptError(name + " must be finite, got " + format_number(v));
  return v;
}

long long get_integer(lua_State* L, int index, const char* key, const std::string& what,
                      std::optional<long long> fallback) {
  const std::string name = what + "." + key;
  lua_getfield(L, index, key);
  if (lua_isnil(L, -1)) {
    lua_pop(L, 1);
    if (fallback) return *fallback;
    throw ScriptError(name + " is required");
  }
  int isint = 0;
  lua_Integer v = lua_tointegerx(L, -1, &isint);
  if (lua_type(L, -1) != LUA_TNUMBER || !isint) type_error(L, name, "an integer");
  lua_pop(L, 1);
  return v;
}

bool get_bool(lua_State* L, int index, const char* key, const std::string& what,
              std::optional<bool> fallback) {
  const std::string name = what + "." + key;
  lua_getfield(L, index, key);
  if (lua_isnil(L, -1)) {
    lua_pop(L, 1);
    if (fallback) return *fallback;
    throw ScriptError(name + " is required");
  }
  if (!lua_isboolean(L, -1)) type_error(L, name, "true or false");
  bool v = lua_toboolean(L, -1);
  lua_pop(L, 1);
  return v;
}

std::string get_string(lua_State* L, int index, const char* key, const std::string& what,
                       std::optional<std::string> fallback) {
  const std::string name = what + "." + key;
  lua_getfield(L, index, key);
  if (lua_isnil(L, -1)) {
    lua_pop(L, 1);
    if (fallback) return *fallback;
    throw ScriptError(name + " is required");
  }
  if (lua_type(L, -1) != LUA_TSTRING) type_error(L, name, "a string");
  std::string v = lua_tostring(L, -1);
  lua_pop(L, 1);
  return v;
}

std::string get_enum(lua_State* L, int index, const char* key, const std::string& what,
                     const std::vector<std::string>& choices, std::optional<std::string> fallback) {
  std::string v = get_string(L, index, key, what, fallback);
  if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
    std::string msg = what + "." + key + ": '" + v + "' is not one of:";
    for (const auto& c : choices) msg += " '" + c + "'";
    std::string near = closest(v, choices);
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    throw ScriptError(msg);
  }
  return v;
}

std::vector<double> to_number_array(lua_State* L, int index, const std::string& what, int n) {
  index = lua_absindex(L, index);
  if (!lua_istable(L, index)) {
    throw ScriptError(what + ": expected a list of " + (n > 0 ? std::to_string(n) + " " : "") +
                      "numbers, got " + luaL_typename(L, index));
  }
  lua_Integer len = luaL_len(L, index);
  if ((n > 0 && len != n) || (n <= 0 && len < 1)) {
    throw ScriptError(what + ": expected " + (n > 0 ? std::to_string(n) : "at least 1") +
                      " numbers, got " + std::to_string(len));
  }
  std::vector<double> out;
  for (lua_Integer k = 1; k <= len; ++k) {
    lua_geti(L, index, k);
    if (lua_type(L, -1) != LUA_TNUMBER) {
      std::string got = luaL_typename(L, -1);
      lua_pop(L, 1);
      throw ScriptError(what + "[" + std::to_string(k) + "]: expected a number, got " + got);
    }
    double v = lua_tonumber(L, -1);
    lua_pop(L, 1);
    if (!std::isfinite(v)) throw ScriptError(what + "[" + std::to_string(k) + "] must be finite");
    out.push_back(v);
  }
  return out;
}

std::vector<double> get_number_array(lua_State* L, int index, const char* key,
                                     const std::string& what, int n) {
  lua_getfield(L, index, key);
  if (lua_isnil(L, -1)) {
    lua_pop(L, 1);
    throw ScriptError(what + "." + key + " is required");
  }
  try {
    auto v = to_number_array(L, -1, what + "." + key, n);
    lua_pop(L, 1);
    return v;
  } catch (...) {
    lua_pop(L, 1);
    throw;
  }
}

void require_positive(double value, const std::string& name) {
  if (!(value > 0.0)) throw ScriptError(name + " must be > 0, got " + format_number(value));
}

void require_range(double value, double lo, double hi, const std::string& name) {
  if (!(value >= lo && value <= hi)) {
    throw ScriptError(name + " must lie in [" + format_number(lo) + ", " + format_number(hi) +
                      "], got " + format_number(value));
  }
}

void push_record(lua_State* L, const std::vector<std::pair<std::string, double>>& fields) {
  lua_createtable(L, 0, static_cast<int>(fields.size()));
  for (const auto& [k, v] : fields) {
    lua_pushnumber(L, v);
    lua_setfield(L, -2, k.c_str());
  }
}

void push_vector(lua_State* L, const double* v, int n) {
  static const char* names[] = {"x", "y", "z"};
  lua_createtable(L, n, n);
  for (int k = 0; k < n; ++k) {
    lua_pushnumber(L, v[k]);
    lua_pushvalue(L, -1);
    lua_rawseti(L, -3, k + 1);
    lua_setfield(L, -2, names[k]);
  }
}

void set_functions(lua_State* L, std::initializer_list<luaL_Reg> functions) {
  for (const auto& f : functions) {
    lua_pushcfunction(L, f.func);
    lua_setfield(L, -2, f.name);
  }
}

}  // namespace slurry::lua
