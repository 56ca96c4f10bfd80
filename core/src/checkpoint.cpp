// Checkpoint files and the state of Scene, RigidBody and a run in progress
// (format in checkpoint.hpp). Each class lists its state once, in
// transfer_state, for both directions: a field added to the save cannot be
// forgotten in the load.
#include "slurry/checkpoint.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "format.hpp"
#include "slurry/scene.hpp"

namespace slurry {

namespace {
constexpr char kMagic[8] = {'S', 'L', 'U', 'R', 'R', 'Y', 'C', 'P'};
constexpr size_t kHeaderBytes = 8 + 4 + 4 + 8 + 8 + 8;

// Archive for transfer_state: writing.
struct Saver {
  StateWriter& w;
  template <class T>
  void scalar(const T& v, const char*) { w.put(v); }
  void text(const std::string& s, const char*) { w.put(s); }
  template <class T>
  void block(const std::vector<T>& v, const char*) { w.put_block(v); }
  template <class M>
  void matrix(const M& m, const char*) { w.put_matrix(m); }
  template <int D>
  void angular(const Angular<D>& a, const char* what) {
    if constexpr (D == 2) {
      scalar(a, what);
    } else {
      matrix(a, what);
    }
  }
};

// Archive for transfer_state: reading, every field bounds-checked.
struct Loader {
  StateReader& r;
  template <class T>
  void scalar(T& v, const char* what) {
    if constexpr (std::is_same_v<T, bool>) {
      v = r.get_bool(what);
    } else {
      v = r.get<T>(what);
    }
  }
  void text(std::string& s, const char* what) { s = r.get_string(what); }
  template <class T>
  void block(std::vector<T>& v, const char* what) { r.get_block(v, what); }
  template <class M>
  void matrix(M& m, const char* what) { r.get_matrix(m, what); }
  template <int D>
  void angular(Angular<D>& a, const char* what) {
    if constexpr (D == 2) {
      scalar(a, what);
    } else {
      matrix(a, what);
    }
  }
};
}  // namespace

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void write_checkpoint_file(const std::filesystem::path& path, const CheckpointHeader& header,
                           const std::string& payload) {
  StateWriter head;
  for (char c : kMagic) head.put(c);
  head.put(header.version);
  head.put(header.dimension);
  head.put(header.particles);
  head.put<std::uint64_t>(payload.size());
  head.put(fnv1a(payload));
  auto tmp = path;
  tmp += ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw CheckpointError("cannot write checkpoint " + tmp.string());
  bool ok = std::fwrite(head.bytes().data(), 1, head.bytes().size(), f) == head.bytes().size() &&
            std::fwrite(payload.data(), 1, payload.size(), f) == payload.size();
  // On disk before the rename: a crash right after it must not leave an
  // empty file under the checkpoint's name.
  ok = std::fflush(f) == 0 && ok;
  ok = ::fsync(fileno(f)) == 0 && ok;
  ok = std::fclose(f) == 0 && ok;
  if (!ok) {
    std::filesystem::remove(tmp);
    throw CheckpointError("cannot write checkpoint " + tmp.string() + " (disk full?)");
  }
  std::filesystem::rename(tmp, path);
}

CheckpointHeader read_checkpoint_file(const std::filesystem::path& path, std::string& payload) {
  const std::string name = path.string();
  std::ifstream f(path, std::ios::binary);
  if (!f) throw CheckpointError("checkpoint " + name + ": cannot open it");
  std::ostringstream all;
  all << f.rdbuf();
  std::string bytes = all.str();
  if (bytes.size() < sizeof kMagic || bytes.compare(0, sizeof kMagic, kMagic, sizeof kMagic) != 0) {
    throw CheckpointError("checkpoint " + name + ": not a slurry checkpoint (no SLURRYCP header)");
  }
  if (bytes.size() < kHeaderBytes) throw CheckpointError("checkpoint " + name + ": truncated header");
  StateReader r(bytes.substr(sizeof kMagic, kHeaderBytes - sizeof kMagic), name);
  CheckpointHeader h;
  h.version = r.get<std::uint32_t>("version");
  h.dimension = r.get<std::uint32_t>("dimension");
  h.particles = r.get<std::uint64_t>("particle count");
  const auto length = r.get<std::uint64_t>("payload length");
  const auto hash = r.get<std::uint64_t>("payload hash");
  if (h.version != kCheckpointVersion) {
    throw CheckpointError("checkpoint " + name + ": format version " + std::to_string(h.version) +
                          ", this slurry reads version " + std::to_string(kCheckpointVersion));
  }
  if (h.dimension != 2 && h.dimension != 3) {
    throw CheckpointError("checkpoint " + name + ": dimension " + std::to_string(h.dimension) + " (corrupt header)");
  }
  if (bytes.size() - kHeaderBytes != length) {
    throw CheckpointError("checkpoint " + name + ": " + std::to_string(bytes.size() - kHeaderBytes) +
                          " payload bytes, the header announces " + std::to_string(length) + " (truncated or corrupt)");
  }
  payload = bytes.substr(kHeaderBytes);
  if (fnv1a(payload) != hash) throw CheckpointError("checkpoint " + name + ": checksum mismatch (corrupt file)");
  return h;
}

void RunProgress::save(StateWriter& w) const {
  w.put(t0);
  w.put(t_end);
  w.put(sample_index);
  w.put(stats.steps);
  w.put(stats.wall_time_s);
  w.put(stats.dt_min);
  w.put(stats.dt_max);
  w.put(stats.rho_min_ratio);
  w.put(stats.rho_max_ratio);
  w.put(stats.max_speed);
  w.put(stats.operator_applications);
  w.put(stats.max_operator_applications);
  w.put<std::uint64_t>(warnings.size());
  for (const auto& s : warnings) w.put(s);
}

void RunProgress::load(StateReader& r) {
  t0 = r.get<double>("run t0");
  t_end = r.get<double>("run t_end");
  sample_index = r.get<long>("run sample index");
  stats.steps = r.get<long>("run steps");
  stats.wall_time_s = r.get<double>("run wall time");
  stats.dt_min = r.get<double>("run dt_min");
  stats.dt_max = r.get<double>("run dt_max");
  stats.rho_min_ratio = r.get<double>("run rho_min");
  stats.rho_max_ratio = r.get<double>("run rho_max");
  stats.max_speed = r.get<double>("run max_speed");
  stats.operator_applications = r.get<long>("run operator applications");
  stats.max_operator_applications = r.get<int>("run max operator applications");
  const auto n = r.get<std::uint64_t>("run warnings");
  warnings.clear();
  for (std::uint64_t k = 0; k < n; ++k) warnings.push_back(r.get_string("run warning"));
}

template <int D>
template <class Archive>
void RigidBody<D>::transfer_state(Archive& ar) {
  ar.scalar(M_, "body mass");
  ar.matrix(X_, "body centre");
  ar.matrix(P_, "body momentum");
  ar.template angular<D>(L_, "body angular momentum");
  ar.block(ref_, "body offsets");
  ar.block(m_, "body member masses");
  ar.scalar(I_, "body inertia");
  ar.scalar(theta_, "body angle");
  ar.matrix(Ib_, "body principal moments");
  ar.matrix(q_.coeffs(), "body quaternion");
  ar.matrix(q0_.coeffs(), "body initial quaternion");
  ar.matrix(axis_body_, "body axis");
  ar.scalar(phi_, "body projected angle");
}

template <int D>
void RigidBody<D>::save_state(StateWriter& w) const {
  Saver s{w};
  // transfer_state lists the fields for both directions; saving only reads them.
  const_cast<RigidBody*>(this)->transfer_state(s);
}

template <int D>
void RigidBody<D>::load_state(StateReader& r) {
  Loader l{r};
  transfer_state(l);
}

template <int D>
template <class Archive>
void Scene<D>::transfer_state(Archive& ar) {
  ar.scalar(t_, "time");
  ar.scalar(last_dt_, "last dt");
  ar.scalar(steps_, "step count");
  ar.scalar(a_max_, "largest acceleration");
  ar.scalar(c0_, "sound speed");
  ar.scalar(v_ref_, "reference speed");
  ar.scalar(cell_.offset, "Lees-Edwards offset");
  for_each_particle_array([&](auto& a, const char* name) { ar.block(a, name); });
  ar.matrix(virial_.kinetic, "kinetic stress");
  ar.matrix(virial_.pressure, "pressure stress");
  ar.matrix(virial_.viscous, "viscous stress sum");
  ar.scalar(last_applications_, "operator applications");
  ar.scalar(bodies_ready_, "bodies ready");
  ar.scalar(t_listed_, "neighbour list time");
  ar.scalar(t_checked_, "neighbour check time");
  ar.scalar(list_builds_, "neighbour list builds");
  ar.scalar(renumbered_build_, "renumbered build");
  for (auto& b : bodies_) {
    b.rigid.transfer_state(ar);
    ar.block(b.members, "body members");
    ar.text(b.kind, "body kind");
    ar.matrix(b.F, "body force");
    ar.template angular<D>(b.tau, "body torque");
    ar.matrix(b.Fp, "body pressure force");
    ar.template angular<D>(b.taup, "body pressure torque");
  }
}

namespace {
// What identifies the scene a checkpoint belongs to; compared on load.
template <int D>
std::vector<std::pair<std::string, double>> fingerprint(const SceneConfig<D>& c, size_t particles, size_t bodies) {
  std::vector<std::pair<std::string, double>> f = {
      {"particles", static_cast<double>(particles)},
      {"bodies", static_cast<double>(bodies)},
      {"dx", c.dx},
      {"h", c.h},
      {"kernel", static_cast<double>(c.kernel)},
      {"viscosity_model", static_cast<double>(c.fluid.viscosity_model)},
      {"pressure_gradient", static_cast<double>(c.fluid.pressure_gradient)},
      {"fluid.viscosity", c.fluid.viscosity},
      {"fluid.density", c.fluid.density},
      {"shear_rate", c.shear_rate},
      {"shifting", c.fluid.shifting},
      {"shifting_near_bodies", static_cast<double>(c.fluid.shifting_near_bodies)},
      {"shifting_away_from_bodies", static_cast<double>(c.fluid.shifting_away_from_bodies)},
      {"integrator", static_cast<double>(c.integrator)},
      {"implicit_tolerance", c.implicit_tolerance},
      {"implicit_preconditioner", static_cast<double>(resolved_preconditioner(c))},
      {"renumber_every", static_cast<double>(c.renumber_every)},
      {"neighbour_skin", c.neighbour_skin},
      {"contact_range", c.contact_range},
      {"contact_force", c.contact_force}};
  for (int k = 0; k < D; ++k) f.push_back({"box[" + std::to_string(k + 1) + "]", c.box[k]});
  return f;
}
}  // namespace

template <int D>
void Scene<D>::save_state(StateWriter& w) const {
  w.put<std::int32_t>(D);
  const auto f = fingerprint<D>(config_, x_.size(), bodies_.size());
  w.put<std::uint64_t>(f.size());
  for (const auto& [name, value] : f) {
    w.put(name);
    w.put(value);
  }
  Saver s{w};
  // transfer_state lists the fields for both directions; saving only reads them.
  const_cast<Scene*>(this)->transfer_state(s);
}

template <int D>
void Scene<D>::load_state(StateReader& r) {
  const auto dim = r.get<std::int32_t>("dimension");
  if (dim != D) {
    r.fail("holds a " + std::to_string(dim) + "D scene, this scene is " + std::to_string(D) + "D");
  }
  const auto mine = fingerprint<D>(config_, x_.size(), bodies_.size());
  const auto n = r.get<std::uint64_t>("scene description");
  if (n != mine.size()) r.fail("scene description of another slurry version");
  for (const auto& [name, value] : mine) {
    const std::string saved_name = r.get_string("scene description");
    const double saved = r.get<double>("scene description");
    if (saved_name != name) r.fail("scene description of another slurry version");
    if (saved != value) {
      r.fail("was written for another scene: " + name + " = " + detail::fmt(saved) + " there, " +
             detail::fmt(value) + " here");
    }
  }
  Loader l{r};
  transfer_state(l);
  if (x_.size() != m_.size() || v_.size() != x_.size() || a_.size() != x_.size() || rho_.size() != x_.size()) {
    r.fail("inconsistent particle arrays (corrupt file)");
  }
  // The next step's shifting reads the pair data of the last evaluation: the
  // list is a function of the positions and the cell alone, so rebuilding it
  // from the restored state gives the saved scene's list exactly.
  // (imex: from the positions it was built from, before the corrector drift.
  // The candidates of a skin from the positions of their search, in the cell
  // of that time; their pair data as the last check refreshed them.)
  Cell<D> listed_cell = cell_;
  if (skin_ > 0) listed_cell.set_time(t_listed_);
  const auto& positions = x_listed_.size() == x_.size() ? x_listed_ : x_;
  neighbours_.half = half_lists_apply();  // as build_neighbours would (the saved scene's kind of list)
  std::visit(
      [&](const auto& kernel) {
        neighbours_.build(positions, listed_cell, kernel, skin_);
        if (skin_ > 0 && x_checked_.size() == x_.size()) neighbours_.refresh(x_checked_, cell_, kernel);
      },
      kernel_);
}

template void RigidBody<2>::save_state(StateWriter&) const;
template void RigidBody<3>::save_state(StateWriter&) const;
template void RigidBody<2>::load_state(StateReader&);
template void RigidBody<3>::load_state(StateReader&);
template void Scene<2>::save_state(StateWriter&) const;
template void Scene<3>::save_state(StateWriter&) const;
template void Scene<2>::load_state(StateReader&);
template void Scene<3>::load_state(StateReader&);

}  // namespace slurry
