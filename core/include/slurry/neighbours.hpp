// Cell-linked-list neighbour search, O(N) per step, across periodic and
// Lees-Edwards images. Produces a full neighbour list in CSR form (each pair
// appears for both particles), so every pass writes only to particle i:
// no atomics, and sums in a fixed order whatever the thread count.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <omp.h>

#include "cell.hpp"

namespace slurry {

template <int D>
class NeighbourList {
 public:
  // Neighbours of i are the entries start[i] .. start[i+1]. For each entry:
  // the neighbour j, its Lees-Edwards image (-1, 0, +1), the minimum-image
  // displacement d = x_i - x_j, W(r) and F = (dW/dr)/r, so that
  // grad_i W_ij = F d. Computed once per step, read by every pass.
  std::vector<int> start;
  std::vector<int> index;
  std::vector<signed char> image;
  std::vector<Vec<D>> d;
  std::vector<double> w, f;

  size_t pairs() const { return index.size(); }

  template <class Kernel>
  void build(const std::vector<Vec<D>>& x, const Cell<D>& cell, const Kernel& kernel) {
    const double cutoff = kernel.support();
    const int n = static_cast<int>(x.size());
    for (int k = 0; k < D; ++k) {
      if (cell.L[k] < 2.0 * cutoff) {
        throw std::runtime_error("cell edge " + std::to_string(k + 1) + " (" + std::to_string(cell.L[k]) +
                                 " m) is shorter than twice the kernel support (" +
                                 std::to_string(2 * cutoff) + " m): enlarge the box or lower h");
      }
      nc_[k] = std::max(1, static_cast<int>(std::floor(cell.L[k] / cutoff)));
      cs_[k] = cell.L[k] / nc_[k];
    }
    int ncells = 1;
    for (int k = 0; k < D; ++k) ncells *= nc_[k];
    // Counting sort of particles into cells.
    cell_of_.resize(n);
    cell_start_.assign(ncells + 1, 0);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) cell_of_[i] = cell_index(x[i]);
    for (int i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
    for (int c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
    sorted_.resize(n);
    {
      std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
      for (int i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = i;
    }
    // One pass: each thread lists a contiguous block of particles into its own
    // buffers, then copies them into place. The order of each particle's list
    // is set by the cell structure alone, so it is the same for any thread count.
    const double rc2 = cutoff * cutoff;
    start.assign(n + 1, 0);
#pragma omp parallel
    {
      const int nt = omp_get_num_threads(), tid = omp_get_thread_num();
      const int lo = static_cast<int>(static_cast<long long>(n) * tid / nt);
      const int hi = static_cast<int>(static_cast<long long>(n) * (tid + 1) / nt);
      std::vector<int> cells, lj;
      std::vector<signed char> limg;
      std::vector<Vec<D>> ld;
      for (int i = lo; i < hi; ++i) {
        stencil(cell_of_[i], cell, cutoff, cells);
        const size_t before = lj.size();
        for (int c : cells) {
          for (int s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
            const int j = sorted_[s];
            if (j == i) continue;
            int img;
            const Vec<D> dij = cell.displacement(x[i], x[j], img);
            if (dij.squaredNorm() < rc2) {
              lj.push_back(j);
              limg.push_back(static_cast<signed char>(img));
              ld.push_back(dij);
            }
          }
        }
        start[i + 1] = static_cast<int>(lj.size() - before);
      }
#pragma omp barrier
#pragma omp single
      {
        for (int i = 0; i < n; ++i) start[i + 1] += start[i];
        index.resize(start[n]);
        image.resize(start[n]);
        d.resize(start[n]);
        w.resize(start[n]);
        f.resize(start[n]);
      }
      const int at = start[lo];
      for (size_t k = 0; k < lj.size(); ++k) {
        index[at + k] = lj[k];
        image[at + k] = limg[k];
        d[at + k] = ld[k];
        const double r = ld[k].norm();
        w[at + k] = kernel.W(r);
        f[at + k] = kernel.dWdr(r) / r;
      }
    }
  }

  // Cells holding all particles within `cutoff` of any point in cell c,
  // including the Lees-Edwards shifted row across the y boundaries.
  void stencil(int c, const Cell<D>& cell, double cutoff, std::vector<int>& out) const {
    out.clear();
    std::array<int, D> ci;
    int rest = c;
    for (int k = 0; k < D; ++k) {
      ci[k] = rest % nc_[k];
      rest /= nc_[k];
    }
    const int zr = (D == 3) ? 1 : 0;
    for (int dz = -zr; dz <= zr; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        int cy = ci[1] + dy;
        int image = 0;
        if (cy < 0) {
          cy += nc_[1];
          image = -1;
        } else if (cy >= nc_[1]) {
          cy -= nc_[1];
          image = 1;
        }
        int xlo = ci[0] - 1, xhi = ci[0] + 1;
        if (image != 0 && cell.sheared()) {
          // j's image is displaced by image*offset: x_j in [x_i - image*offset +- cutoff].
          const double lo = ci[0] * cs_[0] - image * cell.offset - cutoff;
          const double hi = (ci[0] + 1) * cs_[0] - image * cell.offset + cutoff;
          xlo = static_cast<int>(std::floor(lo / cs_[0]));
          xhi = static_cast<int>(std::floor(hi / cs_[0]));
        }
        for (int cx = xlo; cx <= xhi; ++cx) {
          int wx = ((cx % nc_[0]) + nc_[0]) % nc_[0];
          int id = wx + nc_[0] * cy;
          if constexpr (D == 3) {
            int cz = ((ci[2] + dz) % nc_[2] + nc_[2]) % nc_[2];
            id += nc_[0] * nc_[1] * cz;
          }
          out.push_back(id);
        }
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

 private:
  std::array<int, D> nc_{};
  std::array<double, D> cs_{};
  std::vector<int> cell_of_, cell_start_, sorted_;

  int cell_index(const Vec<D>& p) const {
    int id = 0, stride = 1;
    for (int k = 0; k < D; ++k) {
      int c = static_cast<int>(p[k] / cs_[k]);
      c = std::clamp(c, 0, nc_[k] - 1);
      id += c * stride;
      stride *= nc_[k];
    }
    return id;
  }
};

}  // namespace slurry
