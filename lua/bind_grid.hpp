// sim:sample_grid{...}: the SPH fields on a regular grid as a Lua table,
// written with grid:write_vti / grid:write_csv (bind_grid.cpp).
#pragma once

#include <lua.hpp>

#include <filesystem>
#include <string>

#include "slurry/sample.hpp"

namespace slurry::lua {

// Reads the options table at `opts` (absent: the whole cell at the lattice
// spacing), samples the scene and pushes the grid table.
template <int D>
int sample_grid_lua(lua_State* L, Scene<D>& scene, int opts);
// Registers the grid metatable and slurry.write_vti in the table on top of the stack.
void open_grid_api(lua_State* L);
// A path inside the output folder (relative, no ".."; folders created), for
// `what` in error messages (bind_scene.cpp).
std::filesystem::path output_file(lua_State* L, const std::string& name, const std::string& what);

}  // namespace slurry::lua
