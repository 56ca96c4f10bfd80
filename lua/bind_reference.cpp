#include "study.hpp"

namespace slurry::lua {
// slurry.reference: filled by the reference module.
void open_reference_api(lua_State* L) {
  lua_newtable(L);
  lua_setfield(L, -2, "reference");
}
}  // namespace slurry::lua
