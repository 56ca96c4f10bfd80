// The SPH fields interpolated onto a regular grid (issue 9; the paper's
// Fig. 3: the shear-rate field and streamlines around a body).
//
// At a grid point p the neighbours are the particles within the kernel
// support, found across the periodic and Lees-Edwards images exactly as the
// pair passes find them (Cell::displacement); an image across the y boundary
// carries its x velocity plus image * Cell::velocity_jump(). A grid point
// outside the cell is wrapped into it (Cell::wrap) and its x velocity gets
// the jump of the images it crossed, so a grid may straddle the boundary.
//
// Two weightings, both sums over the neighbours j of V_j f_j w_j with
// V_j = m_j / rho_j and W_j = W(|x_j - p|):
//   shepard: w_j = W_j / sum_k V_k W_k. Exact for constant fields, positive
//            weights (never overshoots); a linear field is off by its
//            gradient times the offset of the neighbours' weighted centroid
//            from p: on a sheared lattice at h = dx, 1.8e-3 (2D) and 4e-3 (3D)
//            times the rate dx (tests/lua/sample_grid_shear.lua).
//   linear:  the Shepard weights with a first-moment correction,
//            w_j = W_j (a + b . (x_j - p)) with a, b chosen so that
//            sum V w = 1 and sum V w (x_j - p) = 0: exact for linear fields
//            at every point (the imposed shear comes back to round-off),
//            weights may be slightly negative. The default.
//
// shear_rate = sqrt(2 E:E), E = sym(G), with G the per-particle SPH velocity
// gradient (the renormalised one the stabilised viscous stress uses)
// interpolated to p, rather than the gridded velocity differentiated: it is
// the rate the model's stress sees, it does not depend on the grid spacing,
// and it is not smeared a second time across the body surface where the
// velocity has a kink. Needs viscosity_model "stabilised" (the one model
// that keeps G per particle), as the particle snapshots' shear_rate.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "scene.hpp"

namespace slurry {

enum class GridWeights { shepard, linear };

template <int D>
struct GridSpec {
  std::array<int, D> n{};  // points per axis (1 only where lo == hi)
  Vec<D> lo = Vec<D>::Zero(), hi = Vec<D>::Zero();
  std::vector<std::string> fields;  // grid_fields() names
  GridWeights weights = GridWeights::linear;
};

// One gridded field: `components` values per point, points in VTK order
// (x fastest, then y, then z).
struct GridField {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

struct SampledGrid {
  int dim = 2;
  std::array<int, 3> n{1, 1, 1};
  std::array<double, 3> origin{0, 0, 0}, spacing{1, 1, 1};
  double time = 0;
  std::vector<GridField> fields;
  size_t points() const { return static_cast<size_t>(n[0]) * n[1] * n[2]; }
  // Point k's coordinate along axis a.
  double coordinate(size_t k, int a) const {
    const size_t i[3] = {k % n[0], (k / n[0]) % n[1], k / (static_cast<size_t>(n[0]) * n[1])};
    return origin[a] + spacing[a] * static_cast<double>(i[a]);
  }
  const GridField* find(const std::string& name) const;
};

// "velocity" (D components), "shear_rate", "density", "pressure".
const std::vector<std::string>& grid_fields();
// Why `field` cannot be sampled in this scene ("" when it can; "unknown field").
template <int D>
std::string grid_field_unavailable(const Scene<D>& scene, const std::string& field);

// Interpolates the scene's particle fields onto the grid (spec checked:
// std::invalid_argument naming the problem). Points without a neighbour
// (possible only with h < dx/sqrt(2)) get NaN.
template <int D>
SampledGrid sample_grid(const Scene<D>& scene, const GridSpec<D>& spec);

}  // namespace slurry
