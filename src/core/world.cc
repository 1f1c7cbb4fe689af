#include "core/world.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/integrator.h"
#include "core/pair_list.h"
#include "core/stable_step.h"

namespace sfrscc::core {

std::vector<Wall> open_box_walls(const Vec3& s) {
  return {Wall{Vec3::UnitZ(), 0.0},     Wall{Vec3::UnitX(), 0.0},     Wall{-Vec3::UnitX(), -s.x()},
          Wall{Vec3::UnitY(), 0.0},     Wall{-Vec3::UnitY(), -s.y()}};
}

std::vector<Wall> closed_box_walls(const Vec3& s) {
  auto w = open_box_walls(s);
  w.push_back(Wall{-Vec3::UnitZ(), -s.z()});
  return w;
}

World::World(const WorldConfig& config)
    : config_(config), list_(config) {
  if (config_.skin_m <= 0) throw std::invalid_argument("skin_m must be > 0");
  if (config_.skin_lookahead_steps < 1) throw std::invalid_argument("skin_lookahead_steps must be >= 1");
  if (config_.fibre_chunk_spheres < 1) throw std::invalid_argument("fibre_chunk_spheres must be >= 1");
  for (int i = 0; i < 3; ++i)
    if (!(std::isfinite(config_.periodic.length_m[i]) && config_.periodic.length_m[i] >= 0)) {
      std::ostringstream msg;
      msg << "periodic box length " << config_.periodic.length_m[i] << " m along axis " << i
          << " must be finite and >= 0 (0: not periodic)";
      throw std::invalid_argument(msg.str());
    }
}

World::~World() = default;

uint32_t World::add_element(const Vec3& x, double rc, double ro, double m, const Vec3& v) {
  if (!(rc > 0) || !(ro >= rc) || !(m > 0)) {
    std::ostringstream msg;
    msg << "element: core radius " << rc << " m must be > 0, outer radius " << ro
        << " m >= core radius, mass " << m << " kg > 0";
    throw std::invalid_argument(msg.str());
  }
  if (elements_.size() >= kFibreBit) throw std::length_error("too many elements");
  auto& E = elements_;
  E.position_m.push_back(x);
  E.velocity_m_per_s.push_back(v);
  E.angular_velocity_rad_per_s.push_back(Vec3::Zero());
  E.force_N.push_back(Vec3::Zero());
  E.torque_N_m.push_back(Vec3::Zero());
  E.core_radius_m.push_back(rc);
  E.outer_radius_m.push_back(ro);
  E.mass_kg.push_back(m);
  E.inertia_kg_m2.push_back(0.4 * m * ro * ro);
  E.fixed.push_back(0);
  const uint32_t e = uint32_t(E.size() - 1);
  list_.add_element(e, x, rc, ro);
  invalidate();
  return e;
}

void World::set_element_fixed(uint32_t e, bool fixed) {
  elements_.fixed.at(e) = fixed ? 1 : 0;
  if (fixed) {
    elements_.velocity_m_per_s[e].setZero();
    elements_.angular_velocity_rad_per_s[e].setZero();
  }
}

void World::set_fibre_geometry(const FibreGeometry& g) {
  if (!fibres_.position_m.empty()) throw std::logic_error("fibre geometry must be set before fibres are added");
  if (g.member_m.empty() || !(g.mass_kg > 0)) throw std::invalid_argument("fibre geometry: no members or no mass");
  fibre_geometry_ = g;
  has_fibre_geometry_ = true;
  list_.set_fibre_geometry(g);
}

uint32_t World::add_fibre(const Vec3& x, const Quat& q, const Vec3& v, const Vec3& L) {
  if (!has_fibre_geometry_) throw std::logic_error("set_fibre_geometry before add_fibre");
  const size_t M = fibre_geometry_.member_m.size();
  if ((fibres_.size() + 1) * M >= (kWallBit & ~kFibreBit)) throw std::length_error("too many fibre spheres");
  auto& F = fibres_;
  F.position_m.push_back(x);
  F.velocity_m_per_s.push_back(v);
  F.orientation.push_back(q.normalized());
  F.angular_momentum_N_m_s.push_back(L);
  F.angular_velocity_rad_per_s.push_back(Vec3::Zero());
  F.force_N.push_back(Vec3::Zero());
  F.torque_N_m.push_back(Vec3::Zero());
  F.member_position_m.resize(F.size() * M);
  const uint32_t f = uint32_t(F.size() - 1);
  const Mat3 R = F.orientation[f].toRotationMatrix();
  for (size_t k = 0; k < M; ++k) F.member_position_m[f * M + k] = x + R * fibre_geometry_.member_m[k];
  list_.add_fibre(f, x, F.orientation[f], M);
  invalidate();
  return f;
}

void World::add_wall(const Wall& w) {
  Wall copy = w;
  copy.normal = w.normal.normalized();
  set_wall_time(copy, time_s_);
  walls_.push_back(copy);
  list_.add_wall(copy.displacement_m);
  invalidate();
}

void World::set_walls(const std::vector<Wall>& walls) {
  walls_.clear();
  list_.clear_walls();
  for (const auto& w : walls) add_wall(w);
}

void World::invalidate() {
  forces_valid_ = false;
  list_.invalidate();  // bodies added or moved by hand: query the broad phase again
}

double World::stable_time_step_s() const {
  // The lightest element that moves (a fixture does not oscillate); all of them if none moves.
  std::vector<double> moving_kg;
  for (size_t e = 0; e < elements_.size(); ++e)
    if (!elements_.fixed[e]) moving_kg.push_back(elements_.mass_kg[e]);
  const BodyMasses m = body_masses(config_, moving_kg.empty() ? elements_.mass_kg : moving_kg,
                                   fibres_.size() > 0 ? &fibre_geometry_ : nullptr);
  return core::stable_time_step_s(config_, m);
}

void World::set_time_step(double dt_s) {
  const double limit = stable_time_step_s();
  if (!(dt_s > 0) || dt_s > limit) {
    std::ostringstream msg;
    msg << "time step dt_s = " << dt_s << " s is outside (0, " << limit
        << "] s: the stable limit (" << config_.dt_safety
        << " x the critical step of the stiffest contact for the smallest effective mass)";
    throw std::invalid_argument(msg.str());
  }
  dt_s_ = dt_s;
}

Vec3 World::fibre_direction(uint32_t f) const { return fibres_.orientation[f] * Vec3::UnitX(); }

// The whole-array loops below (a step that starts by evaluating the forces, a restart) and the
// fused pass between two force evaluations (between_forces) run the same per-body operations
// of core/integrator.h, so both give the same bits.
void World::update_members() {
  const long nf = long(fibres_.size());
#pragma omp parallel for schedule(static) if (nf > kParallelMin)
  for (long f = 0; f < nf; ++f) fibre_integrator().place_members(fibres_, size_t(f));
}

void World::update_fibre_angular_velocity() {
  const long nf = long(fibres_.size());
#pragma omp parallel for schedule(static) if (nf > kParallelMin)
  for (long f = 0; f < nf; ++f) fibre_integrator().set_angular_velocity(fibres_, size_t(f));
}

// Between two force evaluations, in one pass over the bodies: the closing half kick of a step
// with the finiteness test of its end state (close), then the opening half kick and the drift of
// the next step with what its force evaluation needs of each body: the fibre members, the
// angular velocity and the displacement test of the Verlet list (open). Per body these are the
// operations of the former loops (kick, finiteness check, kick, drift, members, angular velocity,
// displacement test), in that order (the same bits), in one fork/join instead of six loops. On
// B1a a step takes 0.2 ms on one core, and at two threads each parallel loop cost about 5 us;
// here each element stays with the thread that evaluates its pairs (PairList::for_own_elements).
World::BetweenForces World::between_forces(bool close, bool open) {
  const long ne = long(elements_.size()), nf = long(fibres_.size());
  double excess = -1, sum = 0;
  const Vec3 shift = list_.frame_shift_m(step_count_ + 1);  // the drift takes the bodies to the next step
  const double shift_norm = shift.norm();
  phases_.begin_team();
#pragma omp parallel reduction(max : excess) reduction(+ : sum) \
    if (!list_.pairs().owner_elements.empty() || ne > kParallelMin || nf > kParallelMin)
  {
    const int tid = omp_get_thread_num();
    phases_.mark(tid, StepPhase::kForkJoin);
    const BetweenForces b = between_on_team(close, open, shift, shift_norm);
    excess = b.excess;
    sum = b.finite_sum;
    phases_.mark(tid, StepPhase::kBetweenForces);
  }
  phases_.mark(0, StepPhase::kForkJoin);  // the join, on the calling thread
  return {excess, sum};
}

// Called by every thread of a team: this thread's share (its owners' elements, a static share of
// the fibres), without a barrier at the end; returns the thread's partial excess and sum.
World::BetweenForces World::between_on_team(bool close, bool open, const Vec3& shift_m, double shift_norm_m) {
  const double h = 0.5 * dt_s_, dt = dt_s_;
  auto& E = elements_;
  auto& F = fibres_;
  const FibreIntegrator fibre = fibre_integrator();
  const long ne = long(E.size()), nf = long(F.size());
  double excess = -1, sum = 0;
  const Vec3 shift = shift_m;  // a local: the stores to the bodies cannot alias it
  const double shift_norm = shift_norm_m;
  list_.pairs().for_own_elements(ne, [&](size_t e) {
    if (close) {
      kick_element(E, e, h);
      sum += E.position_m[e].sum() + E.velocity_m_per_s[e].sum() + E.force_N[e].sum();
    }
    if (open) {
      kick_element(E, e, h);
      drift_element(E, e, dt);
      excess = std::max(excess, list_.element_excess(E, e, shift, shift_norm));
    }
  });
#pragma omp for schedule(static) nowait
  for (long fl = 0; fl < nf; ++fl) {
    const size_t f = size_t(fl);
    if (close) {
      fibre.kick(F, f, h);
      sum += F.position_m[f].sum() + F.velocity_m_per_s[f].sum() + F.force_N[f].sum() + F.torque_N_m[f].sum();
    }
    if (open) {
      fibre.kick(F, f, h);
      fibre.drift(F, f, dt);
      fibre.place_members(F, f);
      fibre.set_angular_velocity(F, f);
      excess = std::max(excess, list_.fibre_excess(F, f, shift, shift_norm));
    }
  }
  return {excess, sum};
}

namespace {
// Sum of every component. NaN and +-inf propagate through a sum (inf - inf is NaN), so a finite
// sum proves every term finite; three accumulators keep the adds independent (no -ffast-math).
double component_sum(const std::vector<Vec3>& a) {
  double s0 = 0, s1 = 0, s2 = 0;
  for (const Vec3& v : a) {
    s0 += v[0];
    s1 += v[1];
    s2 += v[2];
  }
  return s0 + s1 + s2;
}
}  // namespace

void World::check_finite() const {
  // Fast path, once per step: one streaming sum over the checked arrays. A non-finite sum (a NaN,
  // an inf, or, harmlessly, an overflow of huge finite values) sends us to the scan below, which
  // names the first bad body.
  const double sum = component_sum(elements_.position_m) + component_sum(elements_.velocity_m_per_s) +
                     component_sum(elements_.force_N) + component_sum(fibres_.position_m) +
                     component_sum(fibres_.velocity_m_per_s) + component_sum(fibres_.force_N) +
                     component_sum(fibres_.torque_N_m);
  if (std::isfinite(sum)) return;
  for (size_t e = 0; e < elements_.size(); ++e) {
    if (!elements_.position_m[e].allFinite() || !elements_.velocity_m_per_s[e].allFinite() ||
        !elements_.force_N[e].allFinite()) {
      std::ostringstream msg;
      msg << "non-finite state of element " << e << " at step " << step_count_ << " (t = " << time_s_
          << " s): position " << elements_.position_m[e].transpose() << ", force " << elements_.force_N[e].transpose();
      throw NumericalError(msg.str());
    }
  }
  for (size_t f = 0; f < fibres_.size(); ++f) {
    if (!fibres_.position_m[f].allFinite() || !fibres_.velocity_m_per_s[f].allFinite() ||
        !fibres_.force_N[f].allFinite() || !fibres_.torque_N_m[f].allFinite()) {
      std::ostringstream msg;
      msg << "non-finite state of fibre " << f << " at step " << step_count_ << " (t = " << time_s_
          << " s): centroid " << fibres_.position_m[f].transpose() << ", force " << fibres_.force_N[f].transpose();
      throw NumericalError(msg.str());
    }
  }
}

void World::move_walls(double t_s) {
  for (Wall& w : walls_) set_wall_time(w, t_s);
}

void World::rebuild(int64_t step) {
  if (config_.periodic.any()) wrap_into_box();
  list_.rebuild(ListBodies{elements_, fibres_, fibre_geometry_, walls_, dt_s_, step}, stats_, phases_);
}

// Periodic axes: every centre back into [0, L) before the list is built (its reference poses
// are then the wrapped ones, so the skin test measures true displacements). A fibre moves as a
// whole, by its centre of mass: its members are placed again from the shifted centre.
void World::wrap_into_box() {
  const PeriodicBox& box = config_.periodic;
  for (auto& x : elements_.position_m) x += box.wrap_shift(x);
  const FibreIntegrator fibre = fibre_integrator();
  for (size_t f = 0; f < fibres_.size(); ++f) {
    const Vec3 s = box.wrap_shift(fibres_.position_m[f]);
    if (s.isZero()) continue;
    fibres_.position_m[f] += s;
    fibre.place_members(fibres_, f);
  }
}

void World::compute_forces() {
  update_fibre_angular_velocity();
  finish_forces(list_.needs_rebuild(elements_, fibres_, step_count_), step_count_);
}

void World::rebuild_if_due(bool moved_half_skin, int64_t step) {
  // A wall that moved half the skin may have come within reach of bodies not in the list.
  if (!(moved_half_skin || list_.rebuild_needed() || list_.walls_moved_half_skin(walls_))) return;
  rebuild(step);
  list_.mark_walls(walls_);
}

void World::finish_forces(bool moved_half_skin, int64_t step) {
  rebuild_if_due(moved_half_skin, step);
  evaluate_pairs();
  gather_forces();
  forces_valid_ = true;
}

bool World::mortar_drag_on() const {
  return config_.model == ContactModel::kSfrscc && config_.sfrscc.mortar_drag.viscosity_Pa_s > 0 &&
         fibres_.size() > 0 && elements_.size() > 0;
}

void World::step(int n) {
  if (!(dt_s_ > 0)) set_time_step(stable_time_step_s());
  if (n <= 0) return;
  const double start_s = phases_.lap();
  if (!forces_valid_) {
    update_members();
    move_walls(time_s_);
    compute_forces();
  }
  // Velocity Verlet: kick(dt/2), drift(dt), forces, kick(dt/2). Velocity-dependent forces
  // (dashpots) see the half-step velocities. A step's closing kick and the next step's opening
  // kick and drift are one pass (between_forces). Without the mortar's drag the first step of
  // the call is opened by the team that steps on (run_team), not by a team of its own: a call
  // of one step (a caller that reads the state after every step) then forks one team, not two.
  // Unless that team is of one thread (no owners) while the pass alone would use them all.
  const bool drag = mortar_drag_on();
  const bool team_of_one = list_.pairs().owner_pairs.empty();
  const bool opened = drag || (team_of_one && (long(elements_.size()) > kParallelMin || long(fibres_.size()) > kParallelMin));
  double excess = opened ? between_forces(false, true).excess : -1;
  bool open_in_team = !opened;
  for (int i = 0; i < n;) {
    move_walls(time_s_ + dt_s_);  // the walls at the time of the drifted positions
    if (mortar_drag_on()) {
      // Lie splitting: contacts and gravity, then the mortar's drag (on the whole arrays).
      finish_forces(excess > 0, step_count_ + 1);
      between_forces(true, false);  // the closing half kick (its finiteness sum is not used:
      apply_mortar_drag(dt_s_);     // the state is checked after the drag)
      time_s_ += dt_s_;
      ++step_count_;
      check_finite();
      if (++i < n) {
        if (stop_requested()) break;  // at a whole step: the next one is not opened
        excess = between_forces(false, true).excess;
      }
      continue;
    }
    if (!open_in_team) rebuild_if_due(excess > 0, step_count_ + 1);
    const Team t = run_team(n - i, open_in_team);
    open_in_team = false;
    if (t.steps == 0) {  // the team opened the step and found a rebuild due before its forces
      excess = t.excess;
      continue;
    }
    i += t.steps;
    excess = t.excess;
    if (!std::isfinite(t.finite_sum)) check_finite();  // names the first bad body, throws
    if (t.stopped) break;
  }
  if (phases_.on()) phases_.add_step(phases_.lap() - start_s);
}

// Steps on one team of threads, from the force evaluation of a step (the list is valid) until a
// rebuild is due or `steps` steps are done: the pairs and the forces (Pairs::owner_pairs, the
// boundary rows, the fibre sums), then the closing kick of the step and the opening kick and
// drift of the next (between_on_team), then one barrier at which every thread reads every
// thread's partial results and so takes the same decision. One fork/join per Verlet list
// instead of two per step: two barriers per step without fibres (the pair loop's and this one),
// four with them (the members' sums cleared, the pair loop's, after the fibre sums, this one).
// Each body is still computed by the same operations in the same order, so the
// bits do not depend on the thread count, nor on how the steps are split into teams.
World::Team World::run_team(int steps, bool open_first) {
  size_member_sums();
  struct alignas(64) Slot {  // a cache line per thread
    double excess, finite_sum;
    size_t active;
  };
  std::vector<Slot> slots(size_t(std::max(1, omp_get_max_threads())));
  Team result{0, -1, 0, false};
  const bool fibres = fibres_.size() > 0;
  const int64_t step0 = step_count_;  // the team's positions are those of step0 + 1 at its start
  // The stop request as thread 0 read it before the end-of-step barrier: every thread reads
  // this one value after the barrier and so takes the same decision (not to open the next
  // step). Thread 0 writes it again only after the next pair loop's barrier, when all have read.
  std::atomic<bool> stop_seen{false};
  phases_.begin_team();
  // A team of one without owners: pairs_on_team then evaluates the whole list on thread 0 and
  // has no barrier after it.
#pragma omp parallel if (!list_.pairs().owner_pairs.empty())
  {
    const int tid = omp_get_thread_num(), nth = omp_get_num_threads();
    phases_.mark(tid, StepPhase::kForkJoin);
    bool stop = false;  // seen at the last barrier
    bool rebuild_first = false;
    if (open_first) {
      // The opening kick and drift of the first step (World::between_forces' pass), then the
      // decision every thread takes alike from every thread's excess: a rebuild is due before
      // the forces (on the calling thread: the team ends), or the step goes on here.
      const Vec3 shift = list_.frame_shift_m(step0 + 1);
      const BetweenForces b = between_on_team(false, true, shift, shift.norm());
      slots[size_t(tid)] = {b.excess, 0.0, 0};
      phases_.mark(tid, StepPhase::kBetweenForces);
#pragma omp barrier
      phases_.mark(tid, StepPhase::kWait);
      double excess = -1;
      for (int t = 0; t < nth; ++t) excess = std::max(excess, slots[size_t(t)].excess);
      // The slots are written again only after the pair loop's barrier (a team of more than
      // one thread has owners, hence that barrier), when every thread has read them.
      rebuild_first = excess > 0 || list_.rebuild_needed() || list_.walls_moved_half_skin(walls_);
      if (rebuild_first && tid == 0) result = {0, excess, 0, false};
    }
    for (int k = 1; !rebuild_first; ++k) {
      const size_t active = pairs_on_team();
      if (fibres) {
        // The pair loop's barrier came before the gather: the member sums are complete, and each
        // boundary member's row is gathered by the thread that sums its fibre.
        fibre_sums_on_team();
        phases_.mark(tid, StepPhase::kFibreSums);
#pragma omp barrier
        phases_.mark(tid, StepPhase::kWait);  // the fibre kicks below read every sum
      }
      const bool more = k < steps && !stop;
      const Vec3 shift = list_.frame_shift_m(step0 + k + 1);
      const BetweenForces b = between_on_team(true, more, shift, shift.norm());
      slots[size_t(tid)] = {b.excess, b.finite_sum, active};
      phases_.mark(tid, StepPhase::kBetweenForces);
      if (tid == 0) {
        time_s_ += dt_s_;
        ++step_count_;
        if (more) move_walls(time_s_ + dt_s_);
        stop_seen.store(stop_requested(), std::memory_order_relaxed);
        phases_.mark(tid, StepPhase::kSerial);
      }
#pragma omp barrier
      phases_.mark(tid, StepPhase::kWait);
      stop = stop_seen.load(std::memory_order_relaxed);  // the next step closes without opening another
      double excess = -1, sum = 0;
      for (int t = 0; t < nth; ++t) {
        excess = std::max(excess, slots[size_t(t)].excess);
        sum += slots[size_t(t)].finite_sum;
      }
      // The slots are written again only after the next step's pair-loop barrier, when every
      // thread has read them.
      if (!more || !std::isfinite(sum) || excess > 0 || list_.walls_moved_half_skin(walls_)) {
        if (tid == 0) {
          result = {k, excess, sum, k < steps && !more};
          size_t contacts = 0;
          for (int t = 0; t < nth; ++t) contacts += slots[size_t(t)].active;
          stats_.contacts = contacts;
        }
        phases_.mark(tid, StepPhase::kSerial);
        break;
      }
    }
  }
  phases_.mark(0, StepPhase::kForkJoin);  // the join, on the calling thread
  stats_.pairs = list_.pairs().size();
  forces_valid_ = true;
  return result;
}

void World::apply_mortar_drag(double h) {
  if (!mortar_drag_on()) return;
  const MortarDragParams& md = config_.sfrscc.mortar_drag;
  const auto& E = elements_;
  element_volume_m3_.resize(E.size());
  double d_sum = 0;
  for (size_t e = 0; e < E.size(); ++e) {
    const double r = E.outer_radius_m[e];
    element_volume_m3_[e] = 4.0 / 3.0 * kPi * r * r * r;
    d_sum += 2.0 * r;
  }
  const double cell = md.cell_m > 0 ? md.cell_m : d_sum / double(E.size());
  mortar_field_.build(E.position_m, E.velocity_m_per_s, E.mass_kg, element_volume_m3_, cell);

  // Sample points: members at equal spacing along the wire, ends included; each stands for
  // 1/S of the developed length.
  const FibreGeometry& g = fibre_geometry_;
  const int M = g.members();
  const int S = std::max(2, std::min(md.samples_per_fibre, M));
  const double aspect = g.developed_length_m / (2.0 * g.sphere_radius_m);
  const double c_full = slender_body_drag_per_length(md.viscosity_Pa_s, aspect) * g.developed_length_m / double(S);
  const Vec3 I = g.principal_inertia_kg_m2;
  const bool spin = config_.resolve_fibre_spin;
  auto& F = fibres_;
  const long nf = long(F.size());
#pragma omp parallel for schedule(static) if (nf > kParallelMin)
  for (long f = 0; f < nf; ++f) {
    thread_local std::vector<Vec3> r, u;
    thread_local std::vector<double> c;
    r.resize(size_t(S));
    u.resize(size_t(S));
    c.resize(size_t(S));
    const Mat3 R = F.orientation[f].toRotationMatrix();
    bool any = false;
    for (int j = 0; j < S; ++j) {
      const int k = int(std::lround(double(j) * double(M - 1) / double(S - 1)));
      r[size_t(j)] = R * g.member_m[size_t(k)];
      const MortarField::Sample s = mortar_field_.sample(F.position_m[f] + r[size_t(j)]);
      u[size_t(j)] = s.velocity_m_per_s;
      // Full drag inside the concrete; fading to none where the field holds no elements.
      c[size_t(j)] = c_full * std::min(1.0, s.solid_fraction / md.full_solid_fraction);
      any = any || c[size_t(j)] > 0;
    }
    if (!any) continue;
    Vec3 body_L = R.transpose() * F.angular_momentum_N_m_s[f];
    if (!spin) body_L.x() = 0;
    const Mat3 J = R * I.asDiagonal() * R.transpose();
    const RigidVelocity now{F.velocity_m_per_s[f], R * body_L.cwiseQuotient(I)};
    const RigidVelocity next = implicit_drag_step(now, g.mass_kg, J, r, c, u, h);
    F.velocity_m_per_s[f] = next.v;
    Vec3 L = J * next.w;
    if (!spin) {
      const Vec3 p = R.col(0);
      L -= p * p.dot(L);  // frozen spin: no angular momentum about the shaft (as in kick)
    }
    F.angular_momentum_N_m_s[f] = L;
  }
}

double World::kinetic_energy_J() const {
  double ke = 0;
  for (size_t e = 0; e < elements_.size(); ++e)
    ke += 0.5 * elements_.mass_kg[e] * elements_.velocity_m_per_s[e].squaredNorm() +
          0.5 * elements_.inertia_kg_m2[e] * elements_.angular_velocity_rad_per_s[e].squaredNorm();
  const Vec3 inv_I = fibre_geometry_.principal_inertia_kg_m2.cwiseInverse();
  for (size_t f = 0; f < fibres_.size(); ++f) {
    Vec3 body_L = fibres_.orientation[f].conjugate() * fibres_.angular_momentum_N_m_s[f];
    if (!config_.resolve_fibre_spin) body_L.x() = 0;
    ke += 0.5 * fibre_geometry_.mass_kg * fibres_.velocity_m_per_s[f].squaredNorm() +
          0.5 * body_L.dot(body_L.cwiseProduct(inv_I));
  }
  return ke;
}

double World::max_speed_m_per_s() const {
  double v = 0;
  for (const auto& x : elements_.velocity_m_per_s) v = std::max(v, x.norm());
  for (const auto& x : fibres_.velocity_m_per_s) v = std::max(v, x.norm());
  return v;
}

}  // namespace sfrscc::core
