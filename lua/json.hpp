// Minimal JSON output for summary.json: Lua values and plain C++ values.
#pragma once

#include <lua.hpp>

#include <string>

namespace slurry::lua {

std::string json_quote(const std::string& s);
std::string json_number(double v);  // non-finite numbers become null
// Serialises the Lua value at `index`: a table with keys 1..n is an array,
// any other table an object; functions and userdata are written as strings.
std::string json_from_lua(lua_State* L, int index, int indent = 0);

}  // namespace slurry::lua
