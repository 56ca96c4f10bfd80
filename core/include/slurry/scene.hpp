// A weakly compressible SPH scene in D dimensions: fluid particles on a
// lattice in a periodic or Lees-Edwards cell (physics.md sections 1, 2, 5).
//
// One time step (kick-drift-kick; keep this list true):
//   1. kick      v += a dt/2               (a from the previous evaluation)
//   2. drift     x += v dt; t += dt; Lees-Edwards offset(t); wrap x (remap v_x)
//   3. estimate  v_est = v + a dt/2         (velocity the viscous forces see)
//   4. neighbour search                      (cell lists, once per step)
//   5. density summation (+ div v for the central viscosity), equation of state
//   6. velocity gradient and viscous stress  (stress_tensor model only)
//   7. forces: pressure + viscous            (+ virial when stress is sampled)
//   8. kick      v += a dt/2
//   (3a. with fluid.shifting > 0: fluid particles shifted, after 2b below)
//   With rigid bodies (body.hpp; skipped entirely when there are none):
//   1b. after 1-2: each body is kicked with its force and torque from the
//       previous evaluation (P += F dt/2, L += tau dt/2) and drifted (X += V dt,
//       free rotation over dt);
//   2b. after the wrap: the centre is wrapped into the cell (Lees-Edwards remap
//       of V); members are rebuilt from the body frame, x_i = X + R r_i (a
//       wrapped copy, v_x remapped by the image), v_i = V + omega x R r_i, and
//       v_est_i from the rigid momenta estimated at the end of the step;
//   8b. after 8: F = sum m_i a_i, tau = sum (x_i - X) x m_i a_i over members,
//       P += F dt/2, L += tau dt/2, member velocities from the rigid motion,
//       constraint forces f_i^c = m_i a_i^rigid - m_i a_i^SPH.
//   9. checks (non-finite, density range, runaway energy); Lua callbacks at
//      sample times happen in run(), between steps.
// With integrator = imex the step is instead the linearly implicit one of
// core/src/scene_imex.cpp (predictor drift, pressure at the predicted
// positions, one implicit solve for the velocities, corrector drift).
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "body.hpp"
#include "cell.hpp"
#include "kernels.hpp"
#include "neighbours.hpp"
#include "vec.hpp"

namespace slurry {

namespace detail {
template <int D>
struct ImexWorkspace;  // scene_imex.cpp
}  // namespace detail

enum class KernelType { cubic_spline, wendland_c2 };
enum class EquationOfState { linear, tait };

// Viscous operators (physics.md sections 1 and 7).
//  stress_tensor: the paper's eq. (1), T = eta (G + G^T - 2/d tr G I) from the
//                 renormalised SPH velocity gradient G (exact for linear
//                 fields, so T = 0 for a rigid rotation); the kernel gradient
//                 in the force is renormalised too, so the stress the forces
//                 transmit is T itself. Its two-pass second derivative leaves
//                 grid-scale (zig-zag) modes undamped: unstable in pure shear
//                 at h = dx (physics.md section 7).
//  stabilised:    stress_tensor plus a central pair damping of the part of
//                 v_ij that the gradient does not explain,
//                 dv_ij = v_ij - (G_i + G_j)/2 r_ij (hourglass control in the
//                 manner of Ganzenmueller 2015). dv_ij vanishes for every
//                 linear and, to leading order, every quadratic velocity field,
//                 so it changes neither the viscosity nor the zero force and
//                 stress of a rigid rotation; it damps only the modes the
//                 stress form cannot see. The default. Its strength does move
//                 a resolved flow at O(k^2 dx^2): the stress form alone
//                 dissipates a shear wave at sinc^2(k dx) of the exact rate,
//                 the damping adds in proportion to its strength, and the
//                 strength that makes it exact depends on the wave's direction
//                 on the lattice (cubic spline, h = dx: 2.03 along an axis,
//                 1.18 along the diagonal in 2D; 1.89, 1.07 in 3D;
//                 test_operators), so no one strength removes that error.
//  morris:        Morris et al. (1997); its pair force along v_ij is the
//                 stress eta grad v, which is not symmetric: a rigid rotation
//                 is not stress-free, so it is refused in scenes with bodies.
//  central:       Monaghan (2005) / Espanol & Revenga (2003) central pair
//                 force along r_ij, proportional to v_ij . r_ij, which models
//                 eta (lap v + 2 grad div v); the extra 2 grad div v is taken
//                 back through a viscous pressure (1 + 2/d) eta div v, so the
//                 total is div T of the traceless Newtonian stress. Every pair
//                 force is central (angular momentum conserved) and vanishes
//                 exactly for a rigid rotation.
enum class ViscosityModel { stabilised, stress_tensor, morris, central };

// The pressure term of eq. (1) (FluidConfig::pressure_gradient).
// symmetric: the paper's -m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij.
// renormalised: -m_j (p_i M_i^-T/rho_i^2 + p_j M_j^-T/rho_j^2) grad_i W_ij,
//   with M_i the viscous stress's renormalisation matrix, i.e. the whole stress
//   sigma = -p I + T of eq. (1) renormalised as the stress models already do T:
//   still antisymmetric in i, j (momentum conserved), and its pair virial is
//   sum_i V_i (-p_i I) up to rho_j / rho_i - 1, whatever the particle
//   arrangement. The symmetric form's virial weighs each p_i by the local pair
//   structure instead, so a sheared, disordered fluid turns pressure into
//   shear stress: around rigid spheres at phi 0.075 (4 across) the fluid's
//   pressure part of the shear stress is +5% of eta rate over strain 3-6
//   that way, +0.05% renormalised (reports/batchelor.md).
//   Needs viscosity_model stabilised or stress_tensor (they compute M_i^-1).
//   With imex the solve's pressure change dp enters as dp M_i^-T too (M_i at
//   the predicted positions), so the linearised pressure is the same operator
//   as the pressure it corrects (tests/unit/test_imex.cpp).
enum class PressureGradient { symmetric, renormalised };

// Time integrators.
//  explicit_kdk: the kick-drift-kick step above; dt under the acoustic,
//                viscous and force limits. The default.
//  imex:         linearly implicit Euler (scene_imex.cpp): the pressure at
//                predicted positions explicit, the viscous forces and the
//                pressure change of the velocity correction implicit, one
//                matrix-free BiCGSTAB solve per step over the scene's own
//                operators with the rigid bodies as constraints. No viscous
//                limit: dt = safety * min(implicit_acoustic_factor * acoustic,
//                advective 0.25 h / v_adv, force), whatever the viscosity
//                (v_adv: AdvectiveSpeed below).
enum class Integrator { explicit_kdk, imex };

// imex: the speed in the advective limit 0.25 h / v_adv that caps the step
// (the linearised pressure of the solve needs displacements small against h;
// only displacements relative to neighbours change densities).
//  imposed:   v_adv = v_ref, the largest imposed speed (in a Lees-Edwards cell
//             rate Ly / 2): the default. In a sheared cell it bounds the
//             absolute speed, which grows with the cell height, not the
//             relative motion.
//  peculiar:  v_adv = max_i |v_i - u(y_i)| + |rate| 2h, u the imposed shear
//             flow: the fastest motion of a particle relative to the imposed
//             flow plus the imposed flow's speed across a kernel support, so
//             a bound on how fast a neighbour moves relative to a particle,
//             independent of the cell height. Recomputed every step.
enum class AdvectiveSpeed { imposed, peculiar };

// imex: the preconditioner of the implicit solve (scene_imex.cpp).
// automatic: nearest_laplacian.
enum class ImplicitPreconditioner { automatic, diagonal, nearest_laplacian };

// Which part of the pair forces a force pass computes.
// (implicit: the viscous ones plus the pressure forces of the imex solve's
// pressure change, in one pass.)
enum class ForcePart { all, pressure, viscous, implicit };

const char* to_string(KernelType k);
const char* to_string(ViscosityModel m);
const char* to_string(Integrator i);
const char* to_string(AdvectiveSpeed a);
const char* to_string(EquationOfState e);

// Why a per-particle shear rate cannot be output for this viscous operator
// ("" when it can): only the stabilised model keeps the velocity gradient.
inline std::string shear_rate_unavailable(ViscosityModel m) {
  if (m == ViscosityModel::stabilised) return "";
  return std::string("needs viscosity_model \"stabilised\" (the only model that keeps the velocity gradient "
                     "per particle; this scene uses \"") +
         to_string(m) + "\")";
}

// A run that went unstable or could not go on; the message is the diagnosis.
struct SimulationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct FluidConfig {
  double viscosity = 1.0;               // dynamic viscosity eta [Pa s]
  double density = 1000.0;              // rest density rho0 [kg/m^3]
  std::optional<double> sound_speed;    // c0 [m/s]; automatic when empty
  double background_pressure = 0.0;     // p_b [Pa]
  EquationOfState eos = EquationOfState::linear;
  double tait_gamma = 7.0;
  ViscosityModel viscosity_model = ViscosityModel::stabilised;
  PressureGradient pressure_gradient = PressureGradient::symmetric;
  // Strength of the stabilised model's residual damping, relative to the
  // central operator's viscosity (0: the plain stress_tensor form).
  double stabilisation = 1.0;
  // Particle shifting of the fluid (Lind et al. 2012): after the drift each
  // fluid particle moves by
  // dr = -A h v_ref dt sum_j V_j (1 + 0.2 (W_ij / W(dx))^4) grad_i W_ij
  // (at most 0.05 dx per step; pair data from the previous evaluation), its
  // velocity corrected by G dr (stabilised model). Zero on any lattice with
  // inversion symmetry, so a sheared perfect lattice is untouched. A = this
  // value; 0: off. Default 0.5: without it a sheared cell disorders (a 5%
  // jittered cell's apparent viscosity drifts +38% over 20 strain units, the
  // fluid around a spinning disk slows it 10-20%); with it the jittered cell
  // re-orders (eta -0.31% after 20 strain units) and the disk keeps 0.97 of its spin
  // over strain 1.5-3 (tests/unit/test_fluid.cpp, test_bodies.cpp, docs/bodies.md),
  // 0.91 over strain 5-10 at Re_p = 1, partly fluid inertia and partly the
  // fluid's disorder (fluid_disorder; reports/jeffery.md, 'The disk's spin').
  double shifting = 0.5;
  // Which part of the shift a fluid particle within a body member's support
  // takes: full; or tangential, its component along the local body surface
  // normal n = sum_{j in bodies} V_j grad_i W_ij removed (as Lind et al. 2012
  // do at a free surface), so the shifting moves the fluid along the body but
  // not towards or away from it; or none (no shift). Elsewhere the shift is
  // the same.
  enum class NearBodies { full, tangential, none } shifting_near_bodies = NearBodies::full;
  // The shift of the other fluid particles (no member within the support; in
  // a scene without bodies, all of them): full, or none. none with bodies
  // shifts only the fluid next to them: the Jeffery orbit's dependence on A
  // is found there or away from the bodies (reports/jeffery.md).
  enum class AwayFromBodies { full, none } shifting_away_from_bodies = AwayFromBodies::full;
};

template <int D>
struct SceneConfig {
  Vec<D> box = Vec<D>::Ones();
  double dx = 0.1;
  double h = 0.1;
  KernelType kernel = KernelType::cubic_spline;
  FluidConfig fluid;
  double shear_rate = 0.0;                          // Lees-Edwards when non-zero
  enum class Start { shear, rest, function } start = Start::shear;
  std::function<Vec<D>(const Vec<D>&)> initial_velocity;  // Start::function
  double dt_safety = 0.9;                           // dt = safety * min(limits)
  double jitter = 0.0;          // random displacement of the lattice, fraction of dx
  unsigned long seed = 1;       // for the jitter
  // Runaway detection: peculiar kinetic energy above this multiple of the
  // reference energy (1/2 M v_ref^2) stops the run.
  double runaway_factor = 100.0;
  Integrator integrator = Integrator::explicit_kdk;
  // imex: the viscous solve stops when its largest true residual in velocity
  // units (|r_i| / m_i, b - A v' recomputed, not BiCGSTAB's recursive one) is
  // below implicit_tolerance * v_ref (the velocity error is of that order,
  // since (M - dt L)^-1 <= M^-1); more iterations than
  // implicit_max_iterations, or a goal below what rounding reaches, stop the
  // run with a diagnosis. The errors of the
  // steps add up over a run (the guess biases them alike): at 1e-6 they moved
  // the Jeffery ellipse's max angle error by 1-4 deg over one period (K = 42,
  // h = 0.2 mm: 3.98 and 4.62 deg with two preconditioners, 3.00-3.01 deg at
  // 1e-8 and 1e-10; reports/jeffery.md, "The solve's tolerance").
  double implicit_tolerance = 1e-8;
  int implicit_max_iterations = 2000;
  // imex: dt may exceed the acoustic limit by this factor (the pressure is
  // implicit too, so the step stays stable; the accuracy is measured in
  // reports/stability.md).
  double implicit_acoustic_factor = 10.0;
  ImplicitPreconditioner implicit_preconditioner = ImplicitPreconditioner::automatic;
  // imex, laplacian preconditioner: its triangular solves sweep this many
  // blocks of the cell (slabs along the last axis, with separators between
  // them) side by side, one thread each; fewer where the slabs would be
  // thinner than 8 separators. The result depends on the blocks (the
  // unknowns' order changes the incomplete factor), never on the threads.
  int implicit_preconditioner_blocks = 2;
  AdvectiveSpeed implicit_advective_speed = AdvectiveSpeed::imposed;
  // imex: the force limit is sqrt(k h / a_max) with k this, the explicit
  // step's 0.25 sqrt(h / a_max) at the default 1/16. Why a separate knob: in
  // the imex step a fluid particle's whole acceleration is (v' - v) / dt, so
  // the corrector moves it by exactly dt^2 a (scene_imex.cpp, step 4) and
  // this limit caps that move at k h, as the advective limit caps the
  // predictor's at 0.25 h. The largest v' - v, next to a body, hardly
  // shrinks with dt: in the full anisotropy cell at factor 60 it stayed at
  // 4-8e-4 m/s (rate times a sphere's radius: 1.05e-3) for steps of 4e-5 to
  // 4e-4 s (a_max ~ dt^-0.53), so this limit, not the factor, set dt there,
  // and a step cut short by a sample shortens the next one too
  // (reports/table3.md).
  double implicit_force_displacement = 1.0 / 16.0;
  // Every this many steps the particles are renumbered in the order the
  // neighbour list stores them (cell by cell; 0: never), so that the pair
  // passes find a particle's neighbours' data close together in memory.
  // Shear scrambles a lattice's numbering: a 287k-particle imex cell (the
  // paper's anisotropy set-up) stepped 2.3x slower numbered at random than
  // numbered along the lattice, and the full anisotropy run's step grew from
  // ~4.5 to ~7 s over its first few hundred steps with the same number of
  // solver iterations. A renumbering changes no physics, only the order of
  // the sums over particles (round-off); particle_ids() keeps track.
  // Skipped where no neighbour search ran since the last one (the numbering
  // is then the list's order already; see neighbour_skin).
  int renumber_every = 20;
  // The explicit step's neighbour search lists the candidates within the
  // kernel support plus a skin of this fraction of it, and keeps them until
  // a pair from outside could have come within the support
  // (Scene::update_neighbours); each evaluation in between only recomputes
  // the pair data of the candidates (NeighbourList::refresh), without the
  // cell search. 0: the search at every evaluation (the imex step's way,
  // since its corrector moves the particles after the search). Capped where
  // the cell is too small for it (each edge must exceed twice the support
  // plus the skin). Changes the order of the pair sums only (round-off).
  double neighbour_skin = 0.05;
  // Half pair lists (NeighbourList::half: each pair computed once, its terms
  // added to both particles) where every pass the scene runs can take them:
  // the explicit step with Morris viscosity (and so the symmetric pressure
  // gradient) and no bodies. The density, force and shifting passes then
  // do half the pair work and the list holds half the pair data (bench_sph:
  // README, Performance). Changes the order of the pair sums only
  // (round-off); false: the full lists everywhere.
  bool half_lists = true;
  // Contact repulsion between disks / spheres (off at contact_range = 0):
  // with s = |X_A - X_B| - (R_A + R_B) the surface gap (Lees-Edwards minimum
  // image), a central force F = contact_force (1 - s / contact_range) pushes
  // the pair apart while s < contact_range (a linear spring of stiffness
  // contact_force / contact_range, stiffer still once they overlap). Why: the
  // SPH forces alone resolve the lubrication between two spheres only down
  // to a gap of ~h, so in shear they close up and interpenetrate (by up to
  // ~dx / 2, most of the time after strain 1.5 in the 9-sphere cells of
  // reports/batchelor.md); real particles are kept apart by
  // lubrication, roughness and surface forces (paper section 4). Its pair
  // virial is StressParts::contacts. Explicit integrator only; bodies of
  // other shapes are refused.
  double contact_range = 0.0;   // [m]
  double contact_force = 0.0;   // [N] at s = 0
};

// The preconditioner a scene's imex solve uses (automatic resolved).
template <int D>
ImplicitPreconditioner resolved_preconditioner(const SceneConfig<D>& c) {
  return c.implicit_preconditioner == ImplicitPreconditioner::automatic ? ImplicitPreconditioner::nearest_laplacian
                                                                        : c.implicit_preconditioner;
}

template <int D>
struct StressParts {
  Mat<D> kinetic = Mat<D>::Zero();
  Mat<D> pressure = Mat<D>::Zero();
  Mat<D> viscous = Mat<D>::Zero();
  // The rigid bodies' constraint forces, -(1/V) sum_B sum_{i in B} f_i^c (x) (x_i - X_B)
  // (physics.md section 5): what the constraints add to the virial of the
  // SPH pair forces. Zero in a scene without bodies.
  Mat<D> bodies = Mat<D>::Zero();
  // The pair virial (pressure + viscous) of the pairs joining a fluid particle
  // and a body member, members of two different bodies, and members of one
  // body; the fluid-fluid pairs' is pressure + viscous less these. Zero in a
  // scene without bodies. Diagnosis only, already in pressure + viscous: the
  // intra-body part cancels against the same body's share of `bodies` (both
  // are internal to a rigid body), so bodies + intra_body is the stresslet of
  // the forces from outside each body, (1/V) sum_B sum_{i in B} f_i^ext (x) (x_i - X_B),
  // up to the members' rigid accelerations.
  Mat<D> fluid_body = Mat<D>::Zero();
  Mat<D> body_body = Mat<D>::Zero();
  Mat<D> intra_body = Mat<D>::Zero();
  // The contact forces' pair virial, -(1/V) sum_pairs F_AB (x) (X_A - X_B)
  // (SceneConfig::contact_range; zero without).
  Mat<D> contacts = Mat<D>::Zero();
  Mat<D> total() const { return kinetic + pressure + viscous + bodies + contacts; }
};

struct TimeStepLimits {
  double acoustic = 0, viscous = 0, force = 0;
  // imex: the viscous limit does not apply, the acoustic one is relaxed by
  // acoustic_factor (SceneConfig::implicit_acoustic_factor), and the
  // advective one, 0.25 h / v_adv, caps it (the linearised pressure needs
  // small displacements per step; v_adv: SceneConfig::implicit_advective_speed).
  bool implicit = false;
  double acoustic_factor = 1, advective = std::numeric_limits<double>::infinity();
  double chosen() const;
  // The limit chosen() comes from ("acoustic", "viscous", "force"; imex:
  // "acoustic x factor", "advective"), for the progress line: a user raising
  // implicit_acoustic_factor sees when another limit takes over (in the full
  // anisotropy cell at factor 60: the force limit, reports/table3.md).
  const char* binding() const;
};

struct RunStats {
  long steps = 0;
  double wall_time_s = 0;
  double dt_min = 0, dt_max = 0;
  double rho_min_ratio = 1, rho_max_ratio = 1;  // density range over the run, / rho0
  double max_speed = 0;                         // peculiar + imposed, over the run
  // imex: viscous-operator applications in the implicit solves (2 per
  // BiCGSTAB iteration, plus 2 per step for the residual and the final forces).
  long operator_applications = 0;
  int max_operator_applications = 0;            // in one step
};

class StateWriter;
class StateReader;

// A run() in progress: everything besides the scene that decides what the
// rest of the run does (sample times, the statistics so far). Saved in
// checkpoints; a run resumed from it continues exactly where it stopped.
struct RunProgress {
  double t0 = 0;                      // the scene's time when run() started
  double t_end = 0;
  long sample_index = 0;              // samples taken so far
  RunStats stats;                     // so far (wall_time_s: summed over sessions)
  std::vector<std::string> warnings;  // issued when the run started
  void save(StateWriter& w) const;
  void load(StateReader& r);
};

// What run() calls besides stepping.
struct RunHooks {
  // At the start and every sample_every of simulated time (steps shortened to land there).
  std::function<void()> on_sample;
  // After every step, after any sample: snapshots, checkpoints, progress
  // display. The scene is between steps, consistent; an exception stops the run.
  std::function<void(const RunProgress&)> after_step;
  // Continue a run saved in a checkpoint (the start sample is not repeated).
  const RunProgress* resume = nullptr;
};

template <int D>
class Scene {
 public:
  static constexpr int dimension = D;
  explicit Scene(SceneConfig<D> config);

  // One time step of size dt (see the step order above).
  void step(double dt);
  // Runs to t_end. dt: fixed step (a warning is returned when it exceeds the
  // stable limit) or automatic when empty. on_sample is called at the start
  // and every sample_every of simulated time (0: never).
  RunStats run(double t_end, std::optional<double> dt, double sample_every,
               const std::function<void()>& on_sample, std::vector<std::string>* warnings = nullptr);
  RunStats run(double t_end, std::optional<double> dt, double sample_every, const RunHooks& hooks,
               std::vector<std::string>* warnings = nullptr);

  // Checkpoints (checkpoint.hpp): the complete dynamic state, bit for bit
  // (particles, bodies, time, step count, Lees-Edwards offset, the last
  // evaluation's per-particle data and dt limit). load_state expects the
  // scene the checkpoint was written from, as built by the same script
  // (same configuration, particles and bodies; checked, CheckpointError
  // otherwise) and rebuilds the neighbour list, so the next step is the one
  // the saved scene would have taken.
  void save_state(StateWriter& w) const;
  void load_state(StateReader& r);
  // Local shear rate sqrt(2 D:D), D = sym(G), from the last evaluation's
  // velocity gradient; available (non-empty) with the stabilised model only,
  // which keeps G per particle.
  std::vector<double> shear_rates() const;

  // Cell-averaged stress [Pa], computed on demand at the current state.
  StressParts<D> stress();
  // Mean v_x of particles in nbins slabs across y: {y_centre, vx}.
  std::vector<std::pair<double, double>> velocity_profile(int nbins) const;
  // Kinetic energy of the velocity relative to the imposed shear [J].
  double peculiar_kinetic_energy() const;
  double kinetic_energy() const;
  Vec<D> total_momentum() const;

  TimeStepLimits limits() const;
  // The limits the scene would have at rest density rho0 (all else equal,
  // the sound speed re-chosen when automatic): what density scaling buys.
  TimeStepLimits limits_at_density(double rho0) const;
  // The largest body's particle Reynolds number rate a^2 rho0 / eta, a its
  // largest member distance from the centre + dx/2 (0 without bodies or shear).
  double body_reynolds() const;
  double time() const { return t_; }
  long steps() const { return steps_; }
  // imex: viscous-operator applications of the last step's solve (0 explicit).
  int last_operator_applications() const { return last_applications_; }
  // imex, laplacian preconditioner: the blocks its last solve swept side by
  // side (config().implicit_preconditioner_blocks or fewer; 0 before any).
  int last_preconditioner_blocks() const { return last_preconditioner_blocks_; }
  double last_dt() const { return last_dt_; }
  size_t size() const { return x_.size(); }
  // Each particle's number when the scene was built (lattice order): the
  // particles are renumbered every config().renumber_every steps, and
  // particle i of the arrays below is the one built as particle_ids()[i].
  const std::vector<int>& particle_ids() const { return id_; }
  double sound_speed() const { return c0_; }
  double reference_speed() const { return v_ref_; }
  double reynolds() const;  // rho0 v_ref L_min / eta
  double mean_neighbours() const;
  // How many times the neighbours were searched for (the cell search; every
  // evaluation without a skin), and the skin they are listed with [m] (0: none).
  long neighbour_builds() const { return list_builds_; }
  double neighbour_skin() const { return skin_; }
  // Smallest distance between neighbouring particles, / dx.
  double min_pair_distance() const;
  // RMS of the particle velocity relative to the imposed shear [m/s].
  double velocity_noise() const;
  // RMS over the fluid particles of h |sum_j V_j grad_i W_ij| (h grad C, the
  // gradient the shifting acts on) from the last evaluation's pair data: zero
  // on any lattice with inversion symmetry (a sheared perfect lattice too),
  // so it measures the fluid's disorder.
  double fluid_disorder() const;
  double particle_mass() const { return m_.empty() ? 0.0 : m_[0]; }
  const SceneConfig<D>& config() const { return config_; }
  const Cell<D>& cell() const { return cell_; }
  std::pair<double, double> density_range() const;  // current min, max / rho0

  // Particle data (structure of arrays).
  const std::vector<Vec<D>>& positions() const { return x_; }
  const std::vector<Vec<D>>& velocities() const { return v_; }
  const std::vector<Vec<D>>& accelerations() const { return a_; }
  const std::vector<double>& densities() const { return rho_; }
  const std::vector<double>& pressures() const { return p_; }
  const std::vector<double>& masses() const { return m_; }
  // The last evaluation's SPH velocity gradient per particle (stabilised
  // model only; empty otherwise), as shear_rates() uses it.
  const std::vector<Mat<D>>& velocity_gradients() const { return G_; }
  const std::variant<CubicSpline<D>, WendlandC2<D>>& kernel() const { return kernel_; }
  // Per-particle viscous pair virial sum_j 1/2 m_i f_ij (x) r_ij [N m], filled by stress().
  const std::vector<Mat<D>>& particle_viscous_virial() const { return particle_virial_; }
  // For tests and set-up: replace positions/velocities, then re-evaluate.
  std::vector<Vec<D>>& mutable_positions() { return x_; }
  std::vector<Vec<D>>& mutable_velocities() { return v_; }
  void reevaluate();

  // Rigid bodies (issue 5; physics.md section 3). A body is the set of
  // lattice particles inside `shape` (found across periodic images); added
  // before the first step. density: the body's density [kg/m^3] (default the
  // fluid's: neutrally buoyant); the members' inertial masses are their SPH
  // masses times density / rho0, while their SPH masses (the sums) stay.
  // Errors (std::invalid_argument): after the first step, with the "morris"
  // viscosity, overlapping an existing body, no particle inside. A body less
  // than 3 particles across its smallest axis draws a warning. Returns its index.
  size_t add_body(const Shape<D>& shape, std::optional<double> density = std::nullopt,
                  std::vector<std::string>* warnings = nullptr);
  size_t body_count() const { return bodies_.size(); }
  // Whether the last neighbour search built half pair lists (SceneConfig::half_lists).
  bool half_lists() const { return neighbours_.half; }
  // Bodies' state; call prepare_bodies() after adding bodies to get their
  // initial forces before the first step (step() does it itself).
  const RigidBody<D>& body(size_t b) const { return bodies_.at(b).rigid; }
  const std::vector<int>& body_members(size_t b) const { return bodies_.at(b).members; }
  const std::string& body_kind(size_t b) const { return bodies_.at(b).kind; }
  // Total SPH force and torque on the members at the last evaluation, plus
  // the contact repulsion's force (SceneConfig::contact_range).
  const Vec<D>& body_force(size_t b) const { return bodies_.at(b).F; }
  const Angular<D>& body_torque(size_t b) const { return bodies_.at(b).tau; }
  // imex: the pressure part of that torque (the pressure term of eq. (1) on the
  // members; the rest is viscous). The explicit step does not split it: false.
  bool body_pressure_torque_available() const { return config_.integrator == Integrator::imex; }
  const Angular<D>& body_pressure_torque(size_t b) const { return bodies_.at(b).taup; }
  // Per-particle constraint force f_i^c = m_i a_i^rigid - m_i a_i^SPH [N]
  // (zero for fluid particles; empty in a scene without bodies).
  const std::vector<Vec<D>>& constraint_forces() const { return fc_; }
  // The constraint-force stresslet of body b, -sum_{i in b} f_i^c (x) (x_i - X) [N m]
  // (f_a r_b order, as the pair virial), at the last evaluation; the cell
  // stress gains sum_b stresslet_b / V. Symmetric to round-off: the
  // constraint forces carry no torque, and no force but the contact
  // repulsion's, spread over the members by mass (no first moment).
  Mat<D> body_stresslet(size_t b) const;
  // Body index of each particle (-1: fluid); empty in a scene without bodies.
  const std::vector<int>& body_of() const { return body_of_; }
  // Sets the members on their rigid motion and evaluates the forces.
  void prepare_bodies();
  // For tests and set-up, before the first step: the body's velocity and
  // angular velocity (replacing those taken from the fluid at add_body).
  void set_body_velocity(size_t b, const Vec<D>& V, const Angular<D>& omega);

 private:
  struct BodyState {
    RigidBody<D> rigid;
    std::vector<int> members;
    std::string kind;
    double radius = 0;  // disks and spheres (the contact repulsion); 0 otherwise
    Vec<D> F = Vec<D>::Zero();
    Angular<D> tau{};
    // imex: the pressure part of F and tau (the explicit kicks use only it).
    Vec<D> Fp = Vec<D>::Zero();
    Angular<D> taup{};
  };
  std::vector<BodyState> bodies_;
  std::vector<int> body_of_;
  std::vector<Vec<D>> fc_;
  bool bodies_ready_ = true;
  void bodies_kick_drift(double half, double dt);
  void bodies_place(double half);
  void bodies_finish(double half);
  void body_sums(bool total = true);
  // The contact repulsion's pairs in range (SceneConfig::contact_range): F
  // the force on body a, r = X_a - X_b (Lees-Edwards minimum image).
  struct Contact {
    size_t a, b;
    Vec<D> F, r;
  };
  std::vector<Contact> contacts() const;
  double contact_mass_min_ = std::numeric_limits<double>::infinity();
  void shift_particles(double dt);

  // The IMEX step (scene_imex.cpp).
  void step_explicit(double dt);
  void step_imex(double dt);
  // The viscous accelerations L u of a velocity field u (Lees-Edwards jump `jump`).
  void viscous_accelerations(const std::vector<Vec<D>>& u, double jump, std::vector<Vec<D>>& out);
  void evaluate_pressure();
  void imex_solve(double dt);
  // The pressure forces of the density change when the particles move by dt w.
  void pressure_correction(const std::vector<Vec<D>>& w, double dt, std::vector<Vec<D>>& out);
  // Viscous accelerations of u plus the pressure correction of u - *u_old
  // (of u itself when u_old is null: an increment).
  void implicit_accelerations(const std::vector<Vec<D>>& u, double jump, const std::vector<Vec<D>>* u_old, double dt,
                              std::vector<Vec<D>>& out);
  // The solve's buffers, kept from step to step and made on the first imex
  // step (a scene stepped explicitly never makes them). Shared by copies of
  // a scene: each solve overwrites what it reads.
  std::shared_ptr<detail::ImexWorkspace<D>> imex_workspace_;
  detail::ImexWorkspace<D>& workspace();
  std::vector<double> dp_;
  std::vector<Vec<D>> corr_;
  int last_applications_ = 0;
  int last_preconditioner_blocks_ = 0;
  std::vector<Vec<D>> a_p_;       // imex: the pressure accelerations at the predicted positions
  std::vector<Vec<D>> x_listed_;  // imex, a list with a skin: the positions the neighbour list was built from
  void build_neighbours();
  // The neighbour skin (SceneConfig::neighbour_skin; 0: none) and what
  // decides when the candidates are searched for again.
  double skin_ = 0;
  double t_listed_ = 0, t_checked_ = 0;  // the times of the search and of the last check
  std::vector<Vec<D>> x_checked_;        // the positions at the last check
  std::vector<Vec<D>> xi_;               // displacements since the search, less the imposed shear's
  long list_builds_ = 0, renumbered_build_ = -1;
  void update_neighbours();

  SceneConfig<D> config_;
  Cell<D> cell_;
  NeighbourList<D> neighbours_;
  std::variant<CubicSpline<D>, WendlandC2<D>> kernel_;
  double c0_ = 0, v_ref_ = 0, t_ = 0, last_dt_ = 0;
  long steps_ = 0;
  double a_max_ = 0;
  double viscous_stiffness_ = 1;  // operator diagonal relative to the cubic spline at h = dx
  StressParts<D> virial_;
  std::vector<Mat<D>> particle_virial_, pressure_virial_;
  // Per particle, the pair virial by StressParts' pair classes (fluid-body,
  // body-body, intra-body), only in a scene with bodies and a stress pass.
  std::vector<std::array<Mat<D>, 3>> class_virial_;

  std::vector<Vec<D>> x_, v_, v_est_, a_;
  std::vector<double> m_, rho_, p_;
  std::vector<int> id_;  // particle_ids()
  void renumber_particles();
  std::vector<double> viscous_pressure_;  // central model: (1 + 2/d) eta div v
  std::vector<Mat<D>> S_;                 // stress models: T M^-T / rho^2
  std::vector<Mat<D>> P_;                 // renormalised pressure gradient: p M^-T / rho^2 (scratch)
  std::vector<Mat<D>> imex_minv_;         // imex, stress models: M^-1 at the predicted positions (evaluate_pressure)
  std::vector<Mat<D>> G_;                 // stabilised model: velocity gradient
  // Per particle, scratch, so that the pair loops divide once per pair at
  // most (the divider bounded them): p / rho^2 (forces, the symmetric
  // pressure gradient) and the volume m / rho (the stress, force and
  // shifting passes: particle_volumes() fills it from the current densities).
  std::vector<double> pressure_rho2_, volume_, inverse_rho_;
  const double* particle_volumes();
  std::vector<Mat<D>> stress_less_p_;  // forces(): S - P, the renormalised pressure folded in (scratch)

  void place_lattice();
  void check_memory(size_t particles) const;
  void set_masses();
  void choose_sound_speed();
  double automatic_sound_speed(double rho0) const;
  TimeStepLimits limits_for(double rho0, double c0) const;
  double viscous_limit(double rho0) const;  // the explicit one, 0.125 h^2 rho0 / eta_eff
  // v_i less the imposed shear flow u(y_i) (v_i itself in a cell without shear).
  Vec<D> peculiar_velocity(int i) const {
    Vec<D> u = v_[i];
    if (cell_.sheared()) u[0] -= cell_.shear_velocity(x_[i][1]);
    return u;
  }
  void evaluate(bool virial);
  void density_summation(double w0);
  void density_summation_half(double w0);
  bool half_lists_apply() const;
  void require_full_lists(const char* pass) const;
  void viscous_divergence(const std::vector<Vec<D>>& u, double jump);
  void equation_of_state();
  double pressure_slope(double rho) const;
  void viscous_stress(const std::vector<Vec<D>>& u, double jump, const std::vector<Mat<D>>* minv = nullptr,
                      double drho_dt = 0);
  void renormalisation(std::vector<Mat<D>>& minv) const;
  void renormalised_pressure(const std::vector<double>& p, const std::vector<Mat<D>>& minv);
  bool fused_increment_accelerations(const std::vector<Vec<D>>& u, const std::vector<Mat<D>>& minv, double dt,
                                     std::vector<Vec<D>>& out);
  template <ViscosityModel M, bool Virial, ForcePart Part>
  double forces(const std::vector<Vec<D>>& u, double jump, std::vector<Vec<D>>& out);
  template <bool Virial>
  double morris_forces_half(const std::vector<Vec<D>>& u, double jump, std::vector<Vec<D>>& out);
  void sum_pair_virials();
  void check_state(double dt) const;
  std::string worst_particle() const;
  // One list of the state for both directions of a checkpoint (checkpoint.cpp).
  template <class Archive>
  void transfer_state(Archive& ar);
  // f(array, name) for every per-particle array that carries state from one
  // step to the next: what a checkpoint saves (transfer_state) and what
  // renumber_particles permutes. The scratch arrays (dp_, corr_) are written
  // before they are read in every step, so they are in neither.
  template <class F>
  void for_each_particle_array(F&& f) {
    f(x_, "positions");
    f(v_, "velocities");
    f(v_est_, "estimated velocities");
    f(a_, "accelerations");
    f(m_, "masses");
    f(id_, "particle ids");
    f(rho_, "densities");
    f(p_, "pressures");
    f(viscous_pressure_, "viscous pressures");
    f(S_, "viscous stress");
    f(G_, "velocity gradients");
    f(particle_virial_, "viscous virials");
    f(pressure_virial_, "pressure virials");
    f(body_of_, "body membership");
    f(fc_, "constraint forces");
    f(a_p_, "pressure accelerations");
    f(x_listed_, "listed positions");
    f(x_checked_, "checked positions");
    f(xi_, "displacements since the neighbour search");
  }
};

extern template class Scene<2>;
extern template class Scene<3>;

}  // namespace slurry
