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
    // Positions in cell order, so the candidates of a cell are contiguous in memory.
    xs_.resize(n);
#pragma omp parallel for schedule(static)
    for (int s = 0; s < n; ++s) xs_[s] = x[sorted_[s]];
    // Each cell's stencil, once per step (the Lees-Edwards rows move with the
    // offset): neighbour cells with the image shift that applies to every
    // particle in them, so the pair loop needs no minimum-image branches.
    stencil_start_.assign(ncells + 1, 0);
    stencil_.clear();
    {
      std::vector<StencilEntry> entries;
      for (int c = 0; c < ncells; ++c) {
        stencil(c, cell, cutoff, entries);
        stencil_.insert(stencil_.end(), entries.begin(), entries.end());
        stencil_start_[c + 1] = static_cast<int>(stencil_.size());
      }
    }
    // One pass: each thread lists a contiguous block of particles into its own
    // (persistent) buffers, then copies them into place. The order of each
    // particle's list is set by the cell structure alone, so it is the same
    // for any thread count.
    const double rc2 = cutoff * cutoff;
    start.assign(n + 1, 0);
    buffers_.resize(static_cast<size_t>(omp_get_max_threads()));
#pragma omp parallel
    {
      const int nt = omp_get_num_threads(), tid = omp_get_thread_num();
      const int lo = static_cast<int>(static_cast<long long>(n) * tid / nt);
      const int hi = static_cast<int>(static_cast<long long>(n) * (tid + 1) / nt);
      Buffer& buf = buffers_[static_cast<size_t>(tid)];
      buf.j.clear();
      buf.image.clear();
      buf.d.clear();
      for (int i = lo; i < hi; ++i) {
        const int c = cell_of_[i];
        const Vec<D> xi = x[i];
        const size_t before = buf.j.size();
        for (int k = stencil_start_[c]; k < stencil_start_[c + 1]; ++k) {
          const StencilEntry& e = stencil_[k];
          const Vec<D> xi_shifted = xi - e.shift;  // x_i - (x_j + shift) = xi_shifted - x_j
          for (int s = cell_start_[e.cell]; s < cell_start_[e.cell + 1]; ++s) {
            const Vec<D> dij = xi_shifted - xs_[s];
            if (dij.squaredNorm() < rc2) {
              const int j = sorted_[s];
              if (j == i) continue;
              buf.j.push_back(j);
              buf.image.push_back(e.image);
              buf.d.push_back(dij);
            }
          }
        }
        start[i + 1] = static_cast<int>(buf.j.size() - before);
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
      const size_t at = static_cast<size_t>(start[lo]);
      std::copy(buf.j.begin(), buf.j.end(), index.begin() + at);
      std::copy(buf.image.begin(), buf.image.end(), image.begin() + at);
      std::copy(buf.d.begin(), buf.d.end(), d.begin() + at);
      for (size_t k = at; k < at + buf.j.size(); ++k) {
        const double r = d[k].norm();
        w[k] = kernel.W(r);
        f[k] = kernel.dWdr(r) / r;
      }
    }
  }

  // One neighbour cell of a stencil: the images of its particles sit at
  // x_j + shift; `image` is the Lees-Edwards image index (velocity jump).
  struct StencilEntry {
    int cell;
    signed char image;
    Vec<D> shift;
  };

  // Cells holding all particles within `cutoff` of any point in cell c,
  // including the Lees-Edwards shifted row across the y boundaries. Since
  // every edge is at least twice the cutoff, at most one image of a particle
  // lies within the cutoff, so an entry listed with two shifts is harmless.
  void stencil(int c, const Cell<D>& cell, double cutoff, std::vector<StencilEntry>& out) const {
    out.clear();
    std::array<int, D> ci;
    int rest = c;
    for (int k = 0; k < D; ++k) {
      ci[k] = rest % nc_[k];
      rest /= nc_[k];
    }
    auto wrap = [](int raw, int n, int& k) {
      k = raw >= 0 ? raw / n : -((-raw + n - 1) / n);
      return raw - k * n;
    };
    const int zr = (D == 3) ? 1 : 0;
    for (int dz = -zr; dz <= zr; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        int ky;
        const int cy = wrap(ci[1] + dy, nc_[1], ky);
        const int image = cell.sheared() ? ky : 0;
        int xlo = ci[0] - 1, xhi = ci[0] + 1;
        if (image != 0) {
          // j's image is displaced by image*offset: x_j in [x_i - image*offset +- cutoff].
          const double lo = ci[0] * cs_[0] - image * cell.offset - cutoff;
          const double hi = (ci[0] + 1) * cs_[0] - image * cell.offset + cutoff;
          xlo = static_cast<int>(std::floor(lo / cs_[0]));
          xhi = static_cast<int>(std::floor(hi / cs_[0]));
        }
        for (int cx = xlo; cx <= xhi; ++cx) {
          int kx;
          const int wx = wrap(cx, nc_[0], kx);
          StencilEntry e;
          e.cell = wx + nc_[0] * cy;
          e.image = static_cast<signed char>(image);
          e.shift = Vec<D>::Zero();
          e.shift[0] = kx * cell.L[0] + image * cell.offset;
          e.shift[1] = ky * cell.L[1];
          if constexpr (D == 3) {
            int kz;
            const int cz = wrap(ci[2] + dz, nc_[2], kz);
            e.cell += nc_[0] * nc_[1] * cz;
            e.shift[2] = kz * cell.L[2];
          }
          out.push_back(e);
        }
      }
    }
  }

 private:
  std::array<int, D> nc_{};
  std::array<double, D> cs_{};
  std::vector<int> cell_of_, cell_start_, sorted_;
  std::vector<Vec<D>> xs_;
  std::vector<int> stencil_start_;
  std::vector<StencilEntry> stencil_;
  struct Buffer {
    std::vector<int> j;
    std::vector<signed char> image;
    std::vector<Vec<D>> d;
  };
  std::vector<Buffer> buffers_;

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
