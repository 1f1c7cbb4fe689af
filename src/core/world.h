// The DEM world: concrete elements, fibres (rigid clumps), formwork walls, and the time
// stepping that orchestrates the engine's parts:
//   core/pair_laws.h         the pair-law table (each class's law, reach and stiffness)
//   core/stable_step.h       the stable time step of the model
//   core/verlet_list.h       the Verlet list, skins and broad-phase cache
//   core/thread_partition.h  the owners of the pair loop and the boundary gather
//   core/integrator.h        kick, drift and the fibres' free rotor
//   world_forces.cc          the pair loop and the sums onto the bodies
// Data-oriented: structure of arrays per body kind, pair data in parallel arrays sorted by pair
// key (deterministic for any thread count), no allocation in the force loop.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/bodies.h"
#include "core/contact_laws.h"
#include "core/fibre_geometry.h"
#include "core/integrator.h"
#include "core/mortar.h"
#include "core/pair_list.h"
#include "core/params.h"
#include "core/stable_step.h"
#include "core/types.h"
#include "core/verlet_list.h"
#include "core/walls.h"
#include "core/world_config.h"
#include "core/world_phases.h"

namespace sfrscc::core {

// Formwork walls (planes, the moving slump cone): core/walls.h.

// The open-top mould [0,size]^3 (origin at a bottom corner, z up): floor and four sides.
std::vector<Wall> open_box_walls(const Vec3& size_m);
// A closed box (six walls), as in the benchmark cases B1/B2.
std::vector<Wall> closed_box_walls(const Vec3& size_m);

// Stops a cast: a non-finite value appeared in the state. The message names the body.
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct StepStats {
  size_t pairs = 0;          // entries of the Verlet list
  size_t contacts = 0;       // pairs with a non-zero interaction this step
  size_t rebuilds = 0;       // Verlet list rebuilds since start
  size_t broad_phase_queries = 0;  // of those, the rebuilds that queried the broad phase
  size_t boundary_spheres = 0;     // spheres of the last list gathered after the pair loop (threads > 1)
};

class World {
 public:
  explicit World(const WorldConfig& config);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const WorldConfig& config() const { return config_; }

  // Bodies. Element inertia is that of a uniform sphere of the outer radius (2/5 m R^2).
  uint32_t add_element(const Vec3& position_m, double core_radius_m, double outer_radius_m, double mass_kg,
                       const Vec3& velocity_m_per_s = Vec3::Zero());
  void set_element_fixed(uint32_t e, bool fixed);
  // One fibre type per world; must be set before the first add_fibre.
  void set_fibre_geometry(const FibreGeometry& g);
  const FibreGeometry& fibre_geometry() const { return fibre_geometry_; }
  uint32_t add_fibre(const Vec3& position_m, const Quat& orientation, const Vec3& velocity_m_per_s = Vec3::Zero(),
                     const Vec3& angular_momentum_N_m_s = Vec3::Zero());
  // Walls move as their WallMotion prescribes (poses are set at every force evaluation).
  void add_wall(const Wall& w);
  void set_walls(const std::vector<Wall>& walls);
  const std::vector<Wall>& walls() const { return walls_; }

  // Time step. stable_time_step_s() is core::stable_time_step_s (core/stable_step.h) for the
  // current bodies: the lightest moving element and the fibre geometry, if fibres were added.
  double stable_time_step_s() const;
  // Throws std::invalid_argument naming the limit when dt exceeds stable_time_step_s().
  void set_time_step(double dt_s);
  double time_step_s() const { return dt_s_; }

  // Advance n steps (velocity Verlet; fibres: symplectic splitting of the free rotor).
  // Throws NumericalError (state left at the last finite step's values is not guaranteed).
  void step(int n = 1);

  // A request to stop (a flag the program sets from its signal handler; the engine knows no
  // signals), read once per step: step(n) then returns after the step in progress (at least
  // one), with the state a whole number of steps on, as if n had been smaller: a stopped world
  // continues, or is saved and restored, bit for bit. nullptr: none.
  void set_stop_request(const std::atomic<bool>* stop) { stop_ = stop; }
  bool stop_requested() const { return stop_ != nullptr && stop_->load(std::memory_order_relaxed); }

  double time_s() const { return time_s_; }
  int64_t step_count() const { return step_count_; }
  ElementArrays& elements() { return elements_; }
  const ElementArrays& elements() const { return elements_; }
  FibreArrays& fibres() { return fibres_; }
  const FibreArrays& fibres() const { return fibres_; }
  // Unit shaft direction p of fibre f (body x in the world frame).
  Vec3 fibre_direction(uint32_t f) const;
  double kinetic_energy_J() const;
  double max_speed_m_per_s() const;
  StepStats stats() const { return stats_; }
  // Sum over active contacts of |F_n| per pair class (diagnostics, tests).
  size_t contacts_of_class(PairClass c) const;
  // Wall-clock seconds by phase of the stepping, per thread, and of the Verlet rebuilds by part
  // (core/world_phases.h), accumulated while on; turning it on starts from zero. Off by default:
  // then no clock is read. For profiling (sfrscc_bench --phases); no result depends on it.
  void set_phase_timing(bool on) { phases_.set_on(on); }
  PhaseTimes phase_times() const { return phases_.times(); }
  // Call after moving bodies by hand: positions changed, pair list and forces must be rebuilt.
  void invalidate();

  // The contact forces of the last force evaluation, one entry per active body pair contact
  // (sphere pair), for the virial stress of a cell (analysis/rheology.h). Recorded only while
  // set_record_pair_forces(true) (the pair loop then stores every active pair's force). The
  // branch vector joins the bodies' centres of mass, l = x_a - x_b, through the minimum image
  // of the two spheres in a periodic world. Wall contacts are left out.
  struct PairForce {
    uint32_t a, b;  // sphere ids (kFibreBit marks a fibre member)
    Vec3 force_on_a_N;
    Vec3 branch_m;
  };
  void set_record_pair_forces(bool on) { record_pair_forces_ = on; }
  std::vector<PairForce> pair_forces() const;

  // Contact list as flat arrays (restart state): key (a<<32|b), shear force, slider, flags.
  struct ContactState {
    std::vector<uint64_t> key;
    std::vector<double> shear_force_N;  // 3 per contact
    std::vector<double> plastic_m;
    std::vector<uint8_t> flags;  // bit 0: bridge, bit 1: touching, bit 2: near a fibre's hard limit
  };
  ContactState contact_state() const;
  void set_contact_state(const ContactState& s);
  void set_clock(double time_s, int64_t step) { time_s_ = time_s; step_count_ = step; }
  // The body forces and torques set by hand are those of the current state (a restart): the
  // next step starts from them instead of re-evaluating the contacts, which would advance the
  // contact histories a second time.
  void adopt_forces() { forces_valid_ = true; }

  // Sphere ids (pair keys): elements are their index; fibre members set this bit; walls too.
  static constexpr uint32_t kFibreBit = sphere_id::kFibreBit;
  static constexpr uint32_t kWallBit = sphere_id::kWallBit;

 private:
  void update_members();
  void update_fibre_angular_velocity();
  void rebuild(int64_t step);  // the Verlet list for the present poses, those of step `step`
  void wrap_into_box();  // periodic axes: centres into the box (core/periodic.h)
  void compute_forces();
  // The Verlet rebuild, if a body moved half its skin (moved_half_skin), bodies were added, or a
  // wall moved half the skin; then (finish_forces) the force evaluation.
  void rebuild_if_due(bool moved_half_skin, int64_t step);
  void finish_forces(bool moved_half_skin, int64_t step);
  void evaluate_pairs();
  void gather_forces();
  // The fibres' integrator (core/integrator.h) for this world's geometry and spin.
  FibreIntegrator fibre_integrator() const { return {fibre_geometry_, config_.resolve_fibre_spin}; }
  // Between two force evaluations: the closing half kick of a step and its finiteness sum
  // (close), the opening half kick and drift of the next step (open); one pass per body.
  struct BetweenForces {
    double excess;      // > 0: some body moved half its skin (rebuild)
    double finite_sum;  // sum of the checked state (closing): finite iff every value is
  };
  BetweenForces between_forces(bool close, bool open);
  BetweenForces between_on_team(bool close, bool open, const Vec3& frame_shift_m, double frame_shift_norm_m);
  // Steps run by one team of threads (World::run_team): how many, and the last pass's results.
  struct Team {
    int steps;
    double excess, finite_sum;
    bool stopped;  // ended early by the stop request, at a whole step
  };
  // open_first: the team first opens the step (kick, drift, displacement test) and ends at
  // once, with steps = 0 and that pass's excess, if a rebuild is due before the forces.
  Team run_team(int steps, bool open_first);
  // Pieces of the force evaluation called by every thread of a team (orphaned worksharing):
  // the pair loop with the boundary rows (returns the thread's active pairs), the fibre sums.
  size_t pairs_on_team();
  void fibre_sums_on_team();
  void size_member_sums();
  bool mortar_drag_on() const;
  // The mortar's drag on the fibres over h (core/mortar.h), after the Verlet step.
  void apply_mortar_drag(double h);
  void check_finite() const;
  // Poses of the moving walls at time t (one that moved half the skin since the last rebuild
  // calls for a new list, as a body does: VerletList::walls_moved_half_skin).
  void move_walls(double t_s);

  WorldConfig config_;
  ElementArrays elements_;
  FibreArrays fibres_;
  FibreGeometry fibre_geometry_;
  bool has_fibre_geometry_ = false;
  std::vector<Wall> walls_;
  // Per fibre and hard-limit class (core/pair_laws.h, kHardSlots): the members near a hard limit
  // at the last force evaluation (read by the laws) and at this one (counted by the pair loop).
  std::vector<uint32_t> hard_members_last_, hard_members_now_;
  VerletList list_;  // the pairs, skins and broad phase (core/verlet_list.h)
  double dt_s_ = 0;
  double time_s_ = 0;
  int64_t step_count_ = 0;
  bool forces_valid_ = false;
  MortarField mortar_field_;
  std::vector<double> element_volume_m3_;  // outer spheres, for the mortar field
  StepStats stats_;
  bool record_pair_forces_ = false;
  const std::atomic<bool>* stop_ = nullptr;
  PhaseClock phases_;
};

}  // namespace sfrscc::core
