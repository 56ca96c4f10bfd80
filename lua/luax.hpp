// The Lua boundary: strict argument checking, errors that name the script's
// file and line, and C++ exceptions converted to Lua errors at every crossing.
//
// Every C function exported to Lua is wrapped with `protect`: a C++ exception
// thrown inside it becomes a Lua error whose message starts with the location
// of the *user's script* line that made the call (`path/study.lua:12: ...`).
#pragma once

#include <lua.hpp>

#include <initializer_list>
#include <map>
#include <optional>
#include <stdexcept>
#include <new>
#include <string>
#include <string_view>
#include <vector>

namespace slurry::lua {

// An error in what the script asked for. Its message is shown with the
// location of the script line that made the failing call.
struct ScriptError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Raised (as a Lua error) with a message that already carries its location:
// passed through unchanged (for example an error inside an on_sample callback).
struct LocatedError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "path/to/script.lua:LINE:" of the innermost frame that belongs to a user
// script (skipping C functions and slurry's own embedded Lua chunks).
std::string script_where(lua_State* L);

// A number as error messages print it (10 significant digits: 0.35, 1e-06).
std::string format_number(double v);

// Raise a Lua error from C++ code that was called from Lua (never returns).
[[noreturn]] void raise(lua_State* L, const std::string& message);

template <lua_CFunction F>
int protect(lua_State* L) {
  std::string message;
  bool located = false;
  try {
    return F(L);
  } catch (const LocatedError& e) {
    message = e.what();
    located = true;
  } catch (const std::bad_alloc&) {
    message = "out of memory (std::bad_alloc): this call needed more memory than the machine has; "
              "a coarser dx or a smaller box needs less";
  } catch (const std::exception& e) {
    message = e.what();
  }
  // Raised outside the catch block, so the exception object is gone first.
  if (located) {
    lua_pushstring(L, message.c_str());
    return lua_error(L);
  }
  raise(L, message);
}

// Closest word from `choices` to `word` by edit distance (for "did you mean").
std::string closest(std::string_view word, const std::vector<std::string>& choices);

// Checks that the table at `index` only has string keys from `allowed`;
// an unknown key raises "unknown key 'viscosty' in <what> (did you mean 'viscosity'?)".
void check_keys(lua_State* L, int index, const std::string& what,
                const std::vector<std::string>& allowed);

// Typed field access on an options table at absolute `index`.
// Each raises a ScriptError naming `what.key` on a wrong type or value.
bool has_field(lua_State* L, int index, const char* key);
double get_number(lua_State* L, int index, const char* key, const std::string& what,
                  std::optional<double> fallback = std::nullopt);
long long get_integer(lua_State* L, int index, const char* key, const std::string& what,
                      std::optional<long long> fallback = std::nullopt);
bool get_bool(lua_State* L, int index, const char* key, const std::string& what,
              std::optional<bool> fallback = std::nullopt);
std::string get_string(lua_State* L, int index, const char* key, const std::string& what,
                       std::optional<std::string> fallback = std::nullopt);
// A string field restricted to `choices`; a wrong value lists the valid ones.
std::string get_enum(lua_State* L, int index, const char* key, const std::string& what,
                     const std::vector<std::string>& choices,
                     std::optional<std::string> fallback = std::nullopt);
// An array of numbers (a Lua sequence) of length `n` (n < 0: any length >= 1).
std::vector<double> get_number_array(lua_State* L, int index, const char* key,
                                     const std::string& what, int n);
std::vector<double> to_number_array(lua_State* L, int index, const std::string& what, int n);

// Range checks with messages naming the parameter.
void require_positive(double value, const std::string& name);
void require_range(double value, double lo, double hi, const std::string& name);

// Pushes a table {k = v, ...}.
void push_record(lua_State* L, const std::vector<std::pair<std::string, double>>& fields);
void push_vector(lua_State* L, const double* v, int n);

// Registers functions into the table at the top of the stack.
void set_functions(lua_State* L, std::initializer_list<luaL_Reg> functions);

}  // namespace slurry::lua
