// Particle snapshots for ParaView (issue 9): VTK XML UnstructuredGrid (.vtu)
// files, one vertex cell per particle, and .pvd time series.
//
// Arrays are inline "binary": base64 of a UInt64 byte count followed by the
// raw little-endian values, in one base64 stream (as vtkXMLWriter writes
// uncompressed data; header_type="UInt64" on the VTKFile element). Points are
// always 3D: a 2D scene is written at z = 0. Every file is written to
// NAME.tmp and renamed, so ParaView never opens a half-written snapshot.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sample.hpp"
#include "scene.hpp"

namespace slurry::vtk {

// The per-particle fields a snapshot can hold. "position" (the points) is
// always written; "body_id" (-1 for fluid) needs a scene with bodies;
// "shear_rate" (sqrt(2 D:D) from the velocity gradient of the last
// evaluation) needs viscosity_model "stabilised", the one model that keeps
// that gradient per particle.
const std::vector<std::string>& particle_fields();
// The default: everything available without extra work (shear_rate only on request).
template <int D>
std::vector<std::string> default_fields(const Scene<D>& scene);
// Why `field` cannot be written for this scene ("" when it can).
template <int D>
std::string unavailable(const Scene<D>& scene, const std::string& field);

// Writes the particles; throws std::invalid_argument for an unknown or
// unavailable field, std::runtime_error when the file cannot be written.
// Returns the file's size in bytes.
template <int D>
size_t write_particles(const Scene<D>& scene, const std::filesystem::path& path,
                       const std::vector<std::string>& fields);
// The bodies as points at their centres: body_id, velocity, angular_velocity
// (2D: (0, 0, omega_z)), axis (the major axis, unit) and orientation_angle [deg].
template <int D>
size_t write_bodies(const Scene<D>& scene, const std::filesystem::path& path);

// A sampled grid (sample.hpp) as VTK XML ImageData (.vti): WholeExtent from
// the point counts, Origin and Spacing from the grid (a 2D grid is one plane
// at z = 0), point arrays as in the .vtu files (vectors padded to 3
// components). Returns the file's size in bytes.
size_t write_image(const SampledGrid& grid, const std::filesystem::path& path);
// The same grid as CSV: a header x,y[,z] then the fields' columns (velocity as
// vx,vy[,vz]), one row per point in VTK order, `digits` significant digits
// (17: exact round trip); temp file and rename.
size_t write_grid_csv(const SampledGrid& grid, const std::filesystem::path& path, int digits = 17);

// A ParaView time series: one DataSet per entry, file names relative to the .pvd.
struct SeriesEntry {
  double time = 0;
  std::string file;
};
void write_pvd(const std::filesystem::path& path, const std::vector<SeriesEntry>& entries);

// Base64 (RFC 4648, with padding).
std::string base64(const void* data, size_t bytes);

}  // namespace slurry::vtk
