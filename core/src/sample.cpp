#include "slurry/sample.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>

namespace slurry {

namespace {

// Particles binned by cells of edge >= the kernel support (>= 2 per axis,
// since every cell edge is at least twice the support): the candidates of a
// grid point are in the bins its support overlaps, in the rows across the
// y boundary shifted by the Lees-Edwards offset.
template <int D>
struct Bins {
  std::array<int, D> nb{};
  std::array<double, D> size{};
  std::vector<int> start, order;

  Bins(const std::vector<Vec<D>>& x, const Cell<D>& cell, double support) {
    int total = 1;
    for (int k = 0; k < D; ++k) {
      nb[k] = std::max(1, static_cast<int>(std::floor(cell.L[k] / support)));
      size[k] = cell.L[k] / nb[k];
      total *= nb[k];
    }
    std::vector<int> bin(x.size());
    start.assign(total + 1, 0);
    for (size_t i = 0; i < x.size(); ++i) {
      bin[i] = index(x[i]);
      ++start[bin[i] + 1];
    }
    for (int b = 0; b < total; ++b) start[b + 1] += start[b];
    order.resize(x.size());
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < x.size(); ++i) order[fill[bin[i]]++] = static_cast<int>(i);
  }

  int index(const Vec<D>& p) const {
    int id = 0, stride = 1;
    for (int k = 0; k < D; ++k) {
      const int c = std::clamp(static_cast<int>(p[k] / size[k]), 0, nb[k] - 1);
      id += c * stride;
      stride *= nb[k];
    }
    return id;
  }

  static int wrap(int raw, int n) { return ((raw % n) + n) % n; }
  static int floor_div(int raw, int n) { return raw >= 0 ? raw / n : -((-raw + n - 1) / n); }

  // The distinct bins whose particles (or their images) can lie within
  // `support` of q (q inside the cell).
  void candidates(const Vec<D>& q, const Cell<D>& cell, double support, std::vector<int>& out) const {
    out.clear();
    const int ylo = static_cast<int>(std::floor((q[1] - support) / size[1]));
    const int yhi = static_cast<int>(std::floor((q[1] + support) / size[1]));
    int zlo = 0, zhi = 0;
    if constexpr (D == 3) {
      zlo = static_cast<int>(std::floor((q[2] - support) / size[2]));
      zhi = static_cast<int>(std::floor((q[2] + support) / size[2]));
    }
    for (int bz = zlo; bz <= zhi; ++bz) {
      for (int by = ylo; by <= yhi; ++by) {
        // A row across the y boundary holds the images above (+1) or below
        // (-1), displaced in x by image * offset.
        const int image = cell.sheared() ? floor_div(by, nb[1]) : 0;
        const double xc = q[0] - image * cell.offset;
        const int xlo = static_cast<int>(std::floor((xc - support) / size[0]));
        const int xhi = static_cast<int>(std::floor((xc + support) / size[0]));
        for (int bx = xlo; bx <= xhi; ++bx) {
          int id = wrap(bx, nb[0]) + nb[0] * wrap(by, nb[1]);
          if constexpr (D == 3) id += nb[0] * nb[1] * wrap(bz, nb[2]);
          out.push_back(id);
        }
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
};

struct Neighbour {
  int j;
  int image;
  double vw;  // V_j W_j
};

}  // namespace

const GridField* SampledGrid::find(const std::string& name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

const std::vector<std::string>& grid_fields() {
  static const std::vector<std::string> names = {"velocity", "shear_rate", "density", "pressure"};
  return names;
}

template <int D>
std::string grid_field_unavailable(const Scene<D>& scene, const std::string& field) {
  const auto& names = grid_fields();
  if (std::find(names.begin(), names.end(), field) == names.end()) return "unknown field";
  if (field == "shear_rate") return shear_rate_unavailable(scene.config().fluid.viscosity_model);
  return "";
}

template <int D>
SampledGrid sample_grid(const Scene<D>& scene, const GridSpec<D>& spec) {
  for (const auto& f : spec.fields) {
    if (const auto why = grid_field_unavailable(scene, f); !why.empty()) {
      throw std::invalid_argument("field '" + f + "': " + why);
    }
  }
  SampledGrid g;
  g.dim = D;
  g.time = scene.time();
  for (int k = 0; k < D; ++k) {
    if (spec.n[k] < 1 || (spec.n[k] == 1) != (spec.lo[k] == spec.hi[k]) || spec.lo[k] > spec.hi[k]) {
      throw std::invalid_argument("grid axis " + std::to_string(k + 1) +
                                  ": needs lo < hi with n >= 2, or lo == hi with n == 1");
    }
    g.n[k] = spec.n[k];
    g.origin[k] = spec.lo[k];
    g.spacing[k] = spec.n[k] > 1 ? (spec.hi[k] - spec.lo[k]) / (spec.n[k] - 1) : 1.0;
  }
  const size_t np = g.points();
  auto wants = [&](const char* f) { return std::find(spec.fields.begin(), spec.fields.end(), f) != spec.fields.end(); };
  const bool want_v = wants("velocity"), want_rate = wants("shear_rate"), want_rho = wants("density"),
             want_p = wants("pressure");
  std::vector<double> vel(want_v ? np * D : 0), rate(want_rate ? np : 0), rho(want_rho ? np : 0),
      pres(want_p ? np : 0);

  const auto& cell = scene.cell();
  const auto& x = scene.positions();
  const auto& v = scene.velocities();
  const auto& dens = scene.densities();
  const auto& p = scene.pressures();
  const auto& m = scene.masses();
  const auto& G = scene.velocity_gradients();
  const double jump = cell.velocity_jump();
  const double nan = std::numeric_limits<double>::quiet_NaN();

  std::visit(
      [&](const auto& kernel) {
        const double support = kernel.support(), rc2 = support * support;
        const Bins<D> bins(x, cell, support);
#pragma omp parallel
        {
          std::vector<int> cand;
          std::vector<Neighbour> nbr;
          std::vector<Vec<D>> dist;
#pragma omp for schedule(static)
          for (long long kk = 0; kk < static_cast<long long>(np); ++kk) {
            const size_t k = static_cast<size_t>(kk);
            Vec<D> q;
            for (int a = 0; a < D; ++a) q[a] = g.coordinate(k, a);
            // Wrapped into the cell; `crossed` is minus the x velocity jump of the images crossed.
            Vec<D> crossed = Vec<D>::Zero();
            cell.wrap(q, crossed);
            bins.candidates(q, cell, support, cand);
            nbr.clear();
            dist.clear();
            double m0 = 0;
            Vec<D> m1 = Vec<D>::Zero();
            Mat<D> m2 = Mat<D>::Zero();
            for (int b : cand) {
              for (int s = bins.start[b]; s < bins.start[b + 1]; ++s) {
                const int j = bins.order[s];
                int image = 0;
                const Vec<D> d = -cell.displacement(q, x[j], image);  // x_j (image) - q
                const double r2 = d.squaredNorm();
                if (r2 >= rc2) continue;
                const double vw = m[j] / dens[j] * kernel.W(std::sqrt(r2));
                nbr.push_back({j, image, vw});
                dist.push_back(d);
                m0 += vw;
                m1 += vw * d;
                m2 += vw * d * d.transpose();
              }
            }
            // Weights w_j (times V_j W_j): Shepard's 1/m0, or with the
            // first-moment correction a + b.d_j, b = -a m2^-1 m1,
            // a = 1 / (m0 - m1 . m2^-1 m1).
            double a0 = m0 > 0 ? 1.0 / m0 : nan;
            Vec<D> b = Vec<D>::Zero();
            if (spec.weights == GridWeights::linear && m0 > 0) {
              const Eigen::FullPivLU<Mat<D>> lu(m2);
              if (lu.isInvertible()) {
                const Vec<D> y = lu.solve(m1);
                a0 = 1.0 / (m0 - m1.dot(y));
                b = -a0 * y;
              }
            }
            Vec<D> vs = Vec<D>::Zero();
            Mat<D> Gs = Mat<D>::Zero();
            double rs = 0, ps = 0;
            for (size_t e = 0; e < nbr.size(); ++e) {
              const auto& nb = nbr[e];
              const double w = nb.vw * (a0 + b.dot(dist[e]));
              if (want_v) {
                Vec<D> vj = v[nb.j];
                vj[0] += nb.image * jump;
                vs += w * vj;
              }
              if (want_rate) Gs += w * G[nb.j];
              if (want_rho) rs += w * dens[nb.j];
              if (want_p) ps += w * p[nb.j];
            }
            if (nbr.empty()) {
              vs.setConstant(nan);
              Gs.setConstant(nan);
              rs = ps = nan;
            }
            if (want_v) {
              vs[0] -= crossed[0];
              for (int a = 0; a < D; ++a) vel[k * D + a] = vs[a];
            }
            if (want_rate) {
              const Mat<D> E = 0.5 * (Gs + Gs.transpose());
              rate[k] = std::sqrt(2.0 * E.squaredNorm());
            }
            if (want_rho) rho[k] = rs;
            if (want_p) pres[k] = ps;
          }
        }
      },
      scene.kernel());

  for (const auto& f : spec.fields) {
    if (f == "velocity") g.fields.push_back({f, D, std::move(vel)});
    if (f == "shear_rate") g.fields.push_back({f, 1, std::move(rate)});
    if (f == "density") g.fields.push_back({f, 1, std::move(rho)});
    if (f == "pressure") g.fields.push_back({f, 1, std::move(pres)});
  }
  return g;
}

template std::string grid_field_unavailable(const Scene<2>&, const std::string&);
template std::string grid_field_unavailable(const Scene<3>&, const std::string&);
template SampledGrid sample_grid(const Scene<2>&, const GridSpec<2>&);
template SampledGrid sample_grid(const Scene<3>&, const GridSpec<3>&);

}  // namespace slurry
