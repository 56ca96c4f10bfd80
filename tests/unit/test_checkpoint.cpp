// Checkpoints and snapshots (issue 9): a scene saved mid-run and loaded into a
// freshly built copy continues bit-identically (2D with a body in shear, 3D
// with a spheroid); damaged, foreign and mismatched files fail with a
// message; base64 and the .vtu layout are right. And the renumbering of the
// particles (SceneConfig::renumber_every) changes nothing but round-off.
#define BOOST_TEST_MODULE checkpoint
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>

#include "slurry/checkpoint.hpp"
#include "slurry/scene.hpp"
#include "slurry/vtk.hpp"

using namespace slurry;

namespace {
template <int D>
SceneConfig<D> sheared_cell(double dx) {
  SceneConfig<D> c;
  c.dx = dx;
  c.h = dx;
  c.box = Vec<D>::Constant(12 * dx);
  c.fluid.density = 1000;
  c.fluid.viscosity = 0.5;
  c.shear_rate = 20;
  c.jitter = 0.1;  // disorder: shifting does real work
  return c;
}

template <int D>
Scene<D> with_body(const SceneConfig<D>& c, bool body = true) {
  Scene<D> s(c);
  if (!body) return s;
  const Vec<D> centre = Vec<D>::Constant(6 * c.dx);
  Vec<D> axes = Vec<D>::Constant(3.2 * c.dx);
  axes[0] = 5.2 * c.dx;
  Vec<D> axis = Vec<D>::Ones();
  s.add_body(make_ellipsoid<D>(centre, axes, axis));
  return s;
}

template <int D>
void expect_identical(const Scene<D>& a, const Scene<D>& b) {
  BOOST_TEST(a.time() == b.time());
  BOOST_TEST(a.steps() == b.steps());
  bool same = a.size() == b.size();
  for (size_t i = 0; same && i < a.size(); ++i) {
    same = a.positions()[i] == b.positions()[i] && a.velocities()[i] == b.velocities()[i] &&
           a.accelerations()[i] == b.accelerations()[i] && a.densities()[i] == b.densities()[i];
  }
  BOOST_TEST(same);
  BOOST_TEST(a.body_count() == b.body_count());
  if (a.body_count() == 0) return;
  BOOST_TEST(a.body(0).centre() == b.body(0).centre());
  BOOST_TEST(a.body(0).quaternion().coeffs() == b.body(0).quaternion().coeffs());
  BOOST_TEST(a.body(0).angular_momentum() == b.body(0).angular_momentum());
}

template <int D>
void round_trip(double dx, int before, int after, Integrator integrator = Integrator::explicit_kdk,
                ViscosityModel model = ViscosityModel::stabilised, bool body = true) {
  auto c = sheared_cell<D>(dx);
  c.integrator = integrator;
  c.fluid.viscosity_model = model;
  // Renumberings before and after the checkpoint (the particles' order and
  // ids are state too); h = 1.5 dx puts several particles in a search cell,
  // so the cell order is not the lattice's and a renumbering moves particles.
  c.h = 1.5 * dx;
  c.renumber_every = 3;
  Scene<D> a = with_body<D>(c, body);
  const double dt = 0.5 * c.dt_safety * a.limits().chosen();
  for (int k = 0; k < before; ++k) a.step(dt);
  BOOST_TEST(a.half_lists() == (model == ViscosityModel::morris && !body));
  StateWriter w;
  a.save_state(w);
  Scene<D> b = with_body<D>(c, body);  // as a resumed script builds it
  StateReader r(w.bytes(), "test");
  b.load_state(r);
  BOOST_TEST(r.done());
  for (int k = 0; k < after; ++k) {
    const double dta = c.dt_safety * a.limits().chosen(), dtb = c.dt_safety * b.limits().chosen();
    BOOST_TEST(dta == dtb);
    a.step(dta);
    b.step(dtb);
  }
  expect_identical<D>(a, b);
  BOOST_TEST(b.half_lists() == a.half_lists());
  BOOST_TEST_MESSAGE(D << "D checkpoint of " << a.size() << " particles: " << w.bytes().size() << " bytes");
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

BOOST_AUTO_TEST_CASE(resume_is_bit_identical_2d) { round_trip<2>(1e-4, 30, 30); }
BOOST_AUTO_TEST_CASE(resume_is_bit_identical_3d) { round_trip<3>(1e-4, 6, 6); }
// Morris without bodies: the half pair lists (SceneConfig::half_lists), which
// the restored scene must rebuild as half lists, with shifting on.
BOOST_AUTO_TEST_CASE(resume_is_bit_identical_half_lists) {
  round_trip<2>(1e-4, 30, 30, Integrator::explicit_kdk, ViscosityModel::morris, false);
  round_trip<3>(1e-4, 6, 6, Integrator::explicit_kdk, ViscosityModel::morris, false);
}
// The IMEX step's own state (pressure accelerations, the bodies' pressure
// forces, which seed the next solve's guess) is in the checkpoint too.
BOOST_AUTO_TEST_CASE(resume_is_bit_identical_imex) {
  round_trip<2>(1e-4, 10, 10, Integrator::imex);
  round_trip<3>(1e-4, 4, 4, Integrator::imex);
}

namespace {
// The same scene stepped with renumbering every 3 steps and without: particle
// by particle (matched through particle_ids()) and body by body the states
// agree to round-off, and the renumbered scene's numbering did change. A
// renumbering that lost track of a member, an array or a neighbour would
// move particles by a good fraction of dx within a step or two.
template <int D>
void renumbering_changes_only_round_off(Integrator integrator, int steps) {
  auto c = sheared_cell<D>(1e-4);
  c.integrator = integrator;
  c.h = 1.5 * c.dx;  // several particles per search cell: the cell order is not the lattice's
  c.renumber_every = 3;
  Scene<D> a = with_body<D>(c);
  c.renumber_every = 0;
  Scene<D> b = with_body<D>(c);
  const double dt = c.dt_safety * b.limits().chosen();
  for (int k = 0; k < steps; ++k) {
    a.step(dt);
    b.step(dt);
  }
  const auto& id = a.particle_ids();
  int renumbered = 0;
  double dx_worst = 0, dv_worst = 0;
  for (size_t s = 0; s < a.size(); ++s) {
    const size_t i = static_cast<size_t>(id[s]);
    if (i != s) ++renumbered;
    int image = 0;
    dx_worst = std::max(dx_worst, a.cell().displacement(a.positions()[s], b.positions()[i], image).norm());
    dv_worst = std::max(dv_worst, (a.velocities()[s] - b.velocities()[i]).norm());
    BOOST_TEST(a.masses()[s] == b.masses()[i]);
    BOOST_TEST(a.body_of()[s] == b.body_of()[i]);
  }
  BOOST_TEST(renumbered > static_cast<int>(a.size()) / 4);
  BOOST_TEST(b.particle_ids()[a.size() - 1] == static_cast<int>(a.size()) - 1);  // b kept its numbering
  // Explicit: the same sums per particle in the same order, so round-off
  // only (measured: 0 dx and ~5e-16 v_ref). imex: the solve's dot products
  // are summed in another order, so each solve stops at another iterate
  // within its tolerance (implicit_tolerance v_ref, 1e-8): velocities agree
  // to about that, positions to steps dt times that (measured ~3e-9 v_ref,
  // ~6e-11 dx).
  const double v_ref = a.reference_speed();
  const bool imex = integrator == Integrator::imex;
  const double dv_bound = imex ? 3 * c.implicit_tolerance * v_ref : 1e-12 * v_ref;
  const double dx_bound = imex ? steps * dt * dv_bound : 1e-12 * c.dx;
  BOOST_TEST(dx_worst < dx_bound);
  BOOST_TEST(dv_worst < dv_bound);
  BOOST_TEST((a.body(0).centre() - b.body(0).centre()).norm() < dx_bound);
  BOOST_TEST((a.body(0).velocity() - b.body(0).velocity()).norm() < dv_bound);
  for (size_t k = 0; k < a.body_members(0).size(); ++k) {
    BOOST_TEST(id[a.body_members(0)[k]] == b.body_members(0)[k]);  // member k is the same particle
  }
  BOOST_TEST_MESSAGE(D << "D " << to_string(integrator) << ": " << renumbered << " of " << a.size()
                       << " particles renumbered; worst position difference " << dx_worst / c.dx
                       << " dx, velocity " << dv_worst / v_ref << " v_ref");
}
}  // namespace

BOOST_AUTO_TEST_CASE(renumbering_changes_only_round_off_2d) {
  renumbering_changes_only_round_off<2>(Integrator::explicit_kdk, 20);
  renumbering_changes_only_round_off<2>(Integrator::imex, 10);
}

BOOST_AUTO_TEST_CASE(renumbering_changes_only_round_off_3d) {
  renumbering_changes_only_round_off<3>(Integrator::explicit_kdk, 8);
  renumbering_changes_only_round_off<3>(Integrator::imex, 6);
}

BOOST_AUTO_TEST_CASE(damaged_and_foreign_files) {
  const auto dir = std::filesystem::temp_directory_path() / ("slurry_ckpt_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto c = sheared_cell<2>(1e-4);
  Scene<2> a = with_body<2>(c);
  StateWriter w;
  a.save_state(w);
  const auto path = dir / "a.ckpt";
  write_checkpoint_file(path, {kCheckpointVersion, 2, a.size()}, w.bytes());
  std::string payload;
  const auto h = read_checkpoint_file(path, payload);
  BOOST_TEST(h.dimension == 2u);
  BOOST_TEST(h.particles == a.size());
  BOOST_TEST(payload == w.bytes());
  BOOST_TEST(!std::filesystem::exists(dir / "a.ckpt.tmp"));

  std::string bytes;
  {
    std::ifstream f(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), {});
  }
  auto write = [&](const std::string& name, const std::string& content) {
    std::ofstream(dir / name, std::ios::binary) << content;
    return dir / name;
  };
  auto read = [&](const std::filesystem::path& p) {
    return message_of([&] { std::string pl; read_checkpoint_file(p, pl); });
  };
  BOOST_TEST(read(write("text", "hello, not a checkpoint")).find("not a slurry checkpoint") != std::string::npos);
  BOOST_TEST(read(write("short", bytes.substr(0, bytes.size() / 2))).find("truncated or corrupt") != std::string::npos);
  std::string flipped = bytes;
  flipped[flipped.size() - 100] ^= 0x10;
  BOOST_TEST(read(write("flipped", flipped)).find("checksum mismatch") != std::string::npos);
  std::string version = bytes;
  version[8] = 99;
  BOOST_TEST(read(write("version", version)).find("format version 99") != std::string::npos);
  BOOST_TEST(read(dir / "missing").find("cannot open") != std::string::npos);

  // A checkpoint of another scene: the mismatch is named.
  auto other = c;
  other.fluid.viscosity = 0.25;
  Scene<2> b = with_body<2>(other);
  StateReader r(w.bytes(), "a.ckpt");
  const auto m = message_of([&] { b.load_state(r); });
  BOOST_TEST(m.find("checkpoint a.ckpt: was written for another scene: fluid.viscosity = 0.5 there, 0.25 here") !=
             std::string::npos, m);
  Scene<3> three = with_body<3>(sheared_cell<3>(1e-4));
  StateReader r3(w.bytes(), "a.ckpt");
  BOOST_TEST(message_of([&] { three.load_state(r3); }).find("holds a 2D scene, this scene is 3D") != std::string::npos);
  std::filesystem::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(base64_vectors) {
  // RFC 4648 section 10
  BOOST_TEST(vtk::base64("", 0) == "");
  BOOST_TEST(vtk::base64("f", 1) == "Zg==");
  BOOST_TEST(vtk::base64("fo", 2) == "Zm8=");
  BOOST_TEST(vtk::base64("foo", 3) == "Zm9v");
  BOOST_TEST(vtk::base64("foob", 4) == "Zm9vYg==");
  BOOST_TEST(vtk::base64("fooba", 5) == "Zm9vYmE=");
  BOOST_TEST(vtk::base64("foobar", 6) == "Zm9vYmFy");
  const unsigned char high[3] = {0xff, 0xfe, 0x80};
  BOOST_TEST(vtk::base64(high, 3) == "//6A");
}

BOOST_AUTO_TEST_CASE(vtu_fields) {
  const auto dir = std::filesystem::temp_directory_path() / ("slurry_vtu_" + std::to_string(::getpid()));
  Scene<2> s(sheared_cell<2>(1e-4));
  BOOST_TEST(vtk::unavailable(s, "body_id") == "the scene has no bodies");
  BOOST_TEST(vtk::unavailable(s, "shear_rate") == "");
  BOOST_TEST(vtk::unavailable(s, "densty") == "unknown field");
  BOOST_TEST(message_of([&] { vtk::write_particles(s, dir / "x.vtu", {"body_id"}); })
                 .find("snapshot field 'body_id': the scene has no bodies") != std::string::npos);
  const size_t bytes = vtk::write_particles(s, dir / "x.vtu", {"velocity", "shear_rate"});
  BOOST_TEST(std::filesystem::file_size(dir / "x.vtu") == bytes);
  // Every particle of a sheared cell sees the imposed rate (a jittered lattice: within 25%).
  const auto rates = s.shear_rates();
  double mean = 0;
  for (double r : rates) mean += r / rates.size();
  BOOST_TEST(mean == 20.0, boost::test_tools::tolerance(0.25));
  std::filesystem::remove_all(dir);
}
