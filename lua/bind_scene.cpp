#include "study.hpp"

namespace slurry::lua {
void open_scene_api(lua_State*) {}
}  // namespace slurry::lua
