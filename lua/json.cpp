#include "json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "luax.hpp"

namespace slurry::lua {

std::string json_quote(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  // Shorter form when it round-trips.
  char shortbuf[32];
  std::snprintf(shortbuf, sizeof shortbuf, "%.12g", v);
  if (std::strtod(shortbuf, nullptr) == v) return shortbuf;
  return buf;
}

namespace {
constexpr int kMaxDepth = 32;

std::string pad(int indent) { return std::string(static_cast<size_t>(indent) * 2, ' '); }

std::string value_to_json(lua_State* L, int index, int indent, int depth);

std::string table_to_json(lua_State* L, int index, int indent, int depth) {
  if (depth > kMaxDepth) throw ScriptError("summary value nested too deeply (a cycle?)");
  lua_Integer n = static_cast<lua_Integer>(lua_rawlen(L, index));
  // Count keys to decide array vs object.
  lua_Integer count = 0;
  lua_pushnil(L);
  while (lua_next(L, index) != 0) {
    ++count;
    lua_pop(L, 1);
  }
  if (count == 0) return n == 0 ? "{}" : "[]";
  if (count == n) {
    std::string out = "[";
    for (lua_Integer k = 1; k <= n; ++k) {
      lua_rawgeti(L, index, k);
      out += (k > 1 ? ", " : "") + value_to_json(L, lua_gettop(L), indent + 1, depth + 1);
      lua_pop(L, 1);
    }
    return out + "]";
  }
  std::vector<std::pair<std::string, std::string>> items;
  lua_pushnil(L);
  while (lua_next(L, index) != 0) {
    lua_pushvalue(L, -2);
    std::string key = luaL_tolstring(L, -1, nullptr);
    lua_pop(L, 2);  // tolstring result and key copy
    items.emplace_back(key, value_to_json(L, lua_gettop(L), indent + 1, depth + 1));
    lua_pop(L, 1);
  }
  std::sort(items.begin(), items.end());
  std::string out = "{\n";
  for (size_t k = 0; k < items.size(); ++k) {
    out += pad(indent + 1) + json_quote(items[k].first) + ": " + items[k].second;
    out += (k + 1 < items.size()) ? ",\n" : "\n";
  }
  return out + pad(indent) + "}";
}

std::string value_to_json(lua_State* L, int index, int indent, int depth) {
  switch (lua_type(L, index)) {
    case LUA_TNIL: return "null";
    case LUA_TBOOLEAN: return lua_toboolean(L, index) ? "true" : "false";
    case LUA_TNUMBER:
      if (lua_isinteger(L, index)) return std::to_string(lua_tointeger(L, index));
      return json_number(lua_tonumber(L, index));
    case LUA_TSTRING: return json_quote(lua_tostring(L, index));
    case LUA_TTABLE: return table_to_json(L, index, indent, depth);
    default: {
      std::string s = luaL_tolstring(L, index, nullptr);
      lua_pop(L, 1);
      return json_quote(s);
    }
  }
}
}  // namespace

std::string json_from_lua(lua_State* L, int index, int indent) {
  return value_to_json(L, lua_absindex(L, index), indent, 0);
}

}  // namespace slurry::lua
