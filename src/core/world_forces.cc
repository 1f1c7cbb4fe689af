// The force evaluation of a World: the pair loop (each pair's law from the pair-law table,
// core/pair_laws.h), the deterministic sums of the pair forces onto the bodies, and the contact
// state of a restart.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/pair_laws.h"
#include "core/pair_list.h"
#include "core/thread_partition.h"
#include "core/world.h"

namespace sfrscc::core {

using sphere_id::is_member;
using sphere_id::is_wall;
using sphere_id::kFibreBit;
using sphere_id::kWallBit;

// The member sums are sized before any team runs (the team below only writes their elements).
void World::size_member_sums() {
  const size_t nm = fibres_.size() * fibre_geometry_.member_m.size();
  list_.pairs().member_force_N.resize(nm);
  list_.pairs().member_torque_N_m.resize(nm);
  list_.pairs().member_touched.resize(nm);
  hard_members_last_.resize(fibres_.size() * kHardSlots);
  hard_members_now_.resize(fibres_.size() * kHardSlots);
}

void World::evaluate_pairs() {
  size_member_sums();
  size_t active_count = 0;
  phases_.begin_team();
#pragma omp parallel reduction(+ : active_count) if (!list_.pairs().owner_pairs.empty())
  active_count += pairs_on_team();
  stats_.pairs = list_.pairs().size();
  stats_.contacts = active_count;
}

namespace {

// One pair as the laws of core/pair_laws.h read it: the outer radii at hand; the element cores
// and the resolved ball-ball law loaded only by the laws that use them.
struct PairSpheres {
  double ra_m, rb_m;
  const ElementArrays& E;
  const PairList& P;
  uint32_t a, b;
  long p;
  const uint32_t* hard_last;  // World::hard_members_last_
  size_t M;                   // members per fibre
  double core_a_m() const { return E.core_radius_m[a]; }
  double core_b_m() const { return E.core_radius_m[b]; }
  const SixZoneLaw& six_zone() const { return P.ball_ball_law[P.law[p]]; }
  // 1 / max(1, n_a, n_b) over the pair's fibre members (core/pair_laws.h, the shared hard limit).
  double fibre_share(int slot) const {
    uint32_t n = 1;
    if (is_member(a)) n = std::max(n, hard_last[((a & ~kFibreBit) / M) * kHardSlots + slot]);
    if (is_member(b)) n = std::max(n, hard_last[((b & ~kFibreBit) / M) * kHardSlots + slot]);
    return 1.0 / double(n);
  }
};

// The pair loop's work on one pair: the law of its class (the pair-law table), then its force
// to its spheres. Everything is inlined into the loops of World::pairs_on_team: one switch per
// pair (visit_pair_law), no call.
class PairLoop {
 public:
  PairLoop(PairList& P, ElementArrays& E, const FibreArrays& F, const std::vector<Wall>& walls, const FibreGeometry& g,
           const WorldConfig& config, double dt_s, bool record, const uint32_t* hard_last, uint32_t* hard_now)
      : P_(P),
        E_(E),
        F_(F),
        walls_(walls),
        hard_last_(hard_last),
        hard_now_(hard_now),
        M_(g.member_m.size()),
        r_f_(g.sphere_radius_m),
        model_(config.model),
        box_(config.periodic),
        record_(record),
        laws_(config, dt_s) {}

  // Pair p; true when it is in contact this step.
  __attribute__((always_inline)) inline bool evaluate(long p) {
    return visit_pair_law(model_, P_.cls[p], [&](auto law) __attribute__((always_inline)) { return evaluate(law, p); });
  }

 private:
  const Vec3& position(uint32_t id) const {
    return is_member(id) ? F_.member_position_m[id & ~kFibreBit] : E_.position_m[id];
  }
  // Velocity of the sphere's centre and its angular velocity.
  void motion(uint32_t id, const Vec3& x, Vec3& v, Vec3& w) const {
    if (is_member(id)) {
      const uint32_t f = uint32_t((id & ~kFibreBit) / M_);
      w = F_.angular_velocity_rad_per_s[f];
      v = F_.velocity_m_per_s[f] + w.cross(x - F_.position_m[f]);
    } else {
      v = E_.velocity_m_per_s[id];
      w = E_.angular_velocity_rad_per_s[id];
    }
  }
  template <class Law>
  __attribute__((always_inline)) inline bool evaluate(Law, long p);
  void count_near_hard(uint32_t member_id, int slot) {
    uint32_t& n = hard_now_[((member_id & ~kFibreBit) / M_) * kHardSlots + slot];
#pragma omp atomic
    ++n;
  }
  // Adds one side's share to its sphere, with the operations of the boundary gather's add_row
  // (core/thread_partition.cc: f = f + F on the a
  // side, f = f - F on the b side; a member's sums start from zero).
  void scatter_to(uint32_t id, int side, const Vec3& f_on_a, const Vec3& torque) {
    if (is_wall(id)) return;
    Vec3* f;
    Vec3* t;
    if (is_member(id)) {
      const uint32_t s = id & ~kFibreBit;
      if (!P_.member_touched[s]) {
        P_.member_touched[s] = 1;
        P_.member_force_N[s].setZero();
        P_.member_torque_N_m[s].setZero();
      }
      f = &P_.member_force_N[s];
      t = &P_.member_torque_N_m[s];
    } else {
      f = &E_.force_N[id];
      t = &E_.torque_N_m[id];
    }
    if (side == 1) *f -= f_on_a;
    else *f += f_on_a;
    *t += torque;
  }

  PairList& P_;
  ElementArrays& E_;
  const FibreArrays& F_;
  const std::vector<Wall>& walls_;
  const uint32_t* hard_last_;
  uint32_t* hard_now_;
  const size_t M_;
  const double r_f_;
  const ContactModel model_;
  const PeriodicBox box_;
  const bool record_;  // World::set_record_pair_forces: every active pair writes its force
  const LawStep laws_;
};

template <class Law>
inline bool PairLoop::evaluate(Law, long p) {
  constexpr bool wall = Law::kWall;
  const uint32_t a = uint32_t(P_.key[p] >> 32), b = uint32_t(P_.key[p]);
  ContactHistory& h = P_.hist[p];
  // Positions first: most list entries are apart (the skin), and those need no velocities.
  const Vec3& xa = position(a);
  const double ra = Law::kMemberA ? r_f_ : E_.outer_radius_m[a];
  const double rb = wall ? 0.0 : (Law::kMemberB ? r_f_ : E_.outer_radius_m[b]);
  const PairSpheres spheres{ra, rb, E_, P_, a, b, p, hard_last_, M_};
  // Centre distance beyond which the pair's law gives no force and no state to keep.
  const double reach = Law::reach_m(laws_, spheres);
  const Wall* W = wall ? &walls_[b & ~kWallBit] : nullptr;
  Vec3 wall_normal = Vec3::UnitZ();
  const double wall_dist = wall ? wall_distance_m(*W, xa, wall_normal) : 0.0;
  const Vec3 d = wall ? Vec3::Zero() : box_.min_image(xa - position(b));
  if (wall ? wall_dist >= reach : d.squaredNorm() >= reach * reach) {
    // Apart: forget shear, slider and bridge (S >= S_rup breaks it); no force is written, the
    // gather skips inactive pairs. A pair neither touching nor bridged holds no state already
    // (the not-touching path below clears it), so most apart pairs write nothing. Nor is
    // `active` stored unless it changes: on two threads, stores to the lines that hold the
    // other thread's pairs too would bounce them between the cores.
    if (h.touching | h.bridge) h = ContactHistory{};
    if (P_.active[p]) P_.active[p] = 0;
    return false;
  }
  // Kinematics of the two spheres: position, centre velocity, angular velocity.
  Vec3 va, wa, xb = Vec3::Zero(), vb = Vec3::Zero(), wb = Vec3::Zero();
  motion(a, xa, va, wa);
  Vec3 n;
  double dist;
  if (wall) {
    dist = wall_dist;
    n = wall_normal;
    vb = W->velocity_m_per_s;  // a moving wall (the lifted cone) drags what it touches
  } else {
    xb = position(b);
    motion(b, xb, vb, wb);
    dist = d.norm();
    n = dist > 0 ? Vec3(d / dist) : Vec3::UnitZ();
  }
  const double rate = n.dot(va - vb);  // dS/dt: > 0 when separating
  NormalContact c = Law::normal(laws_, spheres, dist, rate, h);
  if constexpr (wall) {
    if (W->friction_mu >= 0) c.mu = W->friction_mu;  // a wall with its own Coulomb coefficient (a bar)
  }
  if (!c.touching) {
    // Separated: the contact forgets its shear and slider state (the bridge keeps its own memory
    // inside the six-zone law). A pair not touching at the last step holds no shear or slider
    // state already (both are set only below, with `touching`): no store then.
    if (h.touching) {
      const uint8_t bridge = h.bridge;
      h = ContactHistory{};
      h.bridge = bridge;
    }
    if (P_.active[p]) P_.active[p] = 0;
    return false;
  }
  // Relative velocity of the contact points (a relative to b), tangential part.
  const double la = c.lever_a_m, lb = c.lever_b_m;
  const Vec3 v_rel = (va + wa.cross(-la * n)) - (vb + wb.cross(lb * n));
  const Vec3 v_t = v_rel - n * n.dot(v_rel);
  if constexpr (Law::kHardSlot >= 0) {
    // Integer counts: atomic adds give the same sums in any order and on any thread count.
    if (h.near_hard) {
      if (is_member(a)) count_near_hard(a, Law::kHardSlot);
      if (is_member(b)) count_near_hard(b, Law::kHardSlot);
    }
  }
  const Vec3 f_t = Law::tangential(laws_, n, v_t, c, h.shear_force_N);
  const Vec3 force_on_a = c.f_n_N * n + f_t;
  const Vec3 torque_a = (-la * n).cross(f_t);
  const Vec3 torque_b = (lb * n).cross(-f_t);
  // A boundary sphere's side goes through the per-pair outputs; the others' straight in.
  const uint8_t gathered = P_.gathered_side[p];
  if (gathered | record_) {
    P_.force_on_a_N[p] = force_on_a;
    P_.torque_a_N_m[p] = torque_a;
    P_.torque_b_N_m[p] = torque_b;
  }
  if (!(gathered & 1)) scatter_to(a, 0, force_on_a, torque_a);
  if (!(gathered & 2)) scatter_to(b, 1, force_on_a, torque_b);
  if (!P_.active[p]) P_.active[p] = 1;
  h.touching = 1;
  return true;
}

}  // namespace

// Called by every thread of a team (a team of one without owners): the orphaned worksharing and
// barriers below bind to it. Returns the thread's count of active pairs.
size_t World::pairs_on_team() {
  const int tid = omp_get_thread_num();
  PairList& P = list_.pairs();
  const long np = long(P.size());
  const size_t M = fibre_geometry_.member_m.size();
  auto& E = elements_;
  const auto& F = fibres_;
  PairLoop loop(P, elements_, fibres_, walls_, fibre_geometry_, config_, dt_s_, record_pair_forces_, hard_members_last_.data(),
                hard_members_now_.data());
  const long ne = long(E.size()), nm = long(F.size() * M);
  const Vec3 g = config_.gravity_m_per_s2;
  // Owners (PairList::owner_pairs): list o is evaluated by thread o; a thread with several lists
  // (fewer threads than owners) takes them in turn. A list's cost is balanced at the rebuild.
  const bool split = !P.owner_pairs.empty();
  size_t active_count = 0;
  // Sums start as the gather's: gravity on an element, zero (at first touch) on a member. Each
  // thread starts its own elements' sums, the only ones it adds to before the barrier below (a
  // boundary element's sum is started again in its gather), so no barrier is needed here; the
  // members are cleared in shares, and waited for (one barrier for both clearing loops).
  const int lists = split ? int(P.owner_pairs.size()) : 1;
  P.for_own_elements(ne, [&](size_t e) {
    E.force_N[e] = E.mass_kg[e] * g;
    E.torque_N_m[e] = Vec3::Zero();
  });
  if (nm > 0) {
    // A contiguous share per thread, cleared as one block (a memset): as a worksharing loop of
    // byte stores it took 5-7 % of B2's step at one thread, as a block 0.2 % (--phases).
    const long T = omp_get_num_threads(), t = omp_get_thread_num();
    std::fill(P.member_touched.begin() + nm * t / T, P.member_touched.begin() + nm * (t + 1) / T, uint8_t(0));
    // The last evaluation's counts of members near a hard limit become the laws' (the barrier
    // below comes before any pair is evaluated), this one's start from zero.
    const long nh = long(hard_members_now_.size());
#pragma omp for schedule(static) nowait
    for (long k = 0; k < nh; ++k) {
      hard_members_last_[size_t(k)] = hard_members_now_[size_t(k)];
      hard_members_now_[size_t(k)] = 0;
    }
    phases_.mark(tid, StepPhase::kStartSums);
#pragma omp barrier
    phases_.mark(tid, StepPhase::kWait);
  } else {
    phases_.mark(tid, StepPhase::kStartSums);
  }
  // The one-thread list and a thread's owned pairs: two loops, without a per-pair branch between
  // them.
  for (int o = omp_get_thread_num(); o < lists; o += omp_get_num_threads()) {
    if (!split) {
      for (long p = 0; p < np; ++p) active_count += loop.evaluate(p);
      break;
    }
    const double start_s = omp_get_wtime();
    for (const uint32_t p : P.owner_pairs[size_t(o)]) active_count += loop.evaluate(long(p));
    P.owner_seconds[size_t(o)] += omp_get_wtime() - start_s;
  }
  phases_.mark(tid, StepPhase::kPairLoop);
  // The boundary spheres, once every pair is evaluated: their rows in pair order.
  if (split) {
#pragma omp barrier
    phases_.mark(tid, StepPhase::kWait);
    gather_boundary_on_team(P, E, g);
    phases_.mark(tid, StepPhase::kGather);
  }
  return active_count;
}

void World::gather_forces() {
#pragma omp parallel if (long(fibres_.size()) > kParallelMin)
  fibre_sums_on_team();
}

// Called by every thread of a team, without a barrier at the end (the caller's).
void World::fibre_sums_on_team() {
  PairList& P = list_.pairs();
  const bool boundary = !P.member_boundary.empty();
  auto& F = fibres_;
  const long nf = long(F.size());
  const size_t M = fibre_geometry_.member_m.size();
  const Vec3 g = config_.gravity_m_per_s2;
  const double m_f = fibre_geometry_.mass_kg;
  // Per fibre: the members' sums (force, and torque about the centroid), member by member.
  // Dynamic chunks of 32 fibres: the fibres' contact counts differ (those in the bulk against
  // those still falling); in halves, the two threads' shares of a C3 cast differed by a third.
#pragma omp for schedule(dynamic, 32) nowait
  for (long fi = 0; fi < nf; ++fi) {
    Vec3 f = m_f * g, t = Vec3::Zero();
    const Vec3 X = F.position_m[fi];
    // The fibre's boundary members first, from their rows (what the pair loop left in their
    // sums is not theirs to keep: gathered_side kept their pairs' shares out).
    if (boundary)
      for (size_t k = 0; k < M; ++k)
        if (P.member_boundary[size_t(fi) * M + k]) gather_member_row(P, uint32_t(size_t(fi) * M + k));
    for (size_t k = 0; k < M; ++k) {
      const size_t s = size_t(fi) * M + k;
      if (!P.member_touched[s]) continue;
      const Vec3& fk = P.member_force_N[s];
      f += fk;
      t += (F.member_position_m[s] - X).cross(fk) + P.member_torque_N_m[s];
    }
    F.force_N[fi] = f;
    F.torque_N_m[fi] = t;
  }
}

size_t World::contacts_of_class(PairClass c) const {
  size_t n = 0;
  for (size_t p = 0; p < list_.pairs().size(); ++p) n += (list_.pairs().cls[p] == c && list_.pairs().active[p]) ? 1 : 0;
  return n;
}

std::vector<World::PairForce> World::pair_forces() const {
  const PairList& P = list_.pairs();
  const size_t M = fibre_geometry_.member_m.size();
  std::vector<PairForce> out;
  if (!record_pair_forces_) return out;
  auto sphere = [&](uint32_t id) -> const Vec3& {
    return is_member(id) ? fibres_.member_position_m[id & ~kFibreBit] : elements_.position_m[id];
  };
  auto centre = [&](uint32_t id) -> const Vec3& {
    return is_member(id) ? fibres_.position_m[(id & ~kFibreBit) / M] : elements_.position_m[id];
  };
  for (size_t p = 0; p < P.size(); ++p) {
    if (!P.active[p] || P.cls[p] == PairClass::kBallWall || P.cls[p] == PairClass::kClumpWall) continue;
    const uint32_t a = uint32_t(P.key[p] >> 32), b = uint32_t(P.key[p]);
    // l = (x_a - s_a) + min_image(s_a - s_b) + (s_b - x_b): exact for a fibre of any length.
    const Vec3 l = (centre(a) - sphere(a)) + config_.periodic.min_image(sphere(a) - sphere(b)) + (sphere(b) - centre(b));
    out.push_back({a, b, P.force_on_a_N[p], l});
  }
  return out;
}

World::ContactState World::contact_state() const {
  ContactState s;
  const PairList& P = list_.pairs();
  for (size_t p = 0; p < P.size(); ++p) {
    s.key.push_back(P.key[p]);
    for (int i = 0; i < 3; ++i) s.shear_force_N.push_back(P.hist[p].shear_force_N[i]);
    s.plastic_m.push_back(P.hist[p].normal_plastic_m);
    s.flags.push_back(uint8_t(P.hist[p].bridge | (P.hist[p].touching << 1) | (P.hist[p].near_hard << 2)));
  }
  return s;
}

void World::set_contact_state(const ContactState& s) {
  PairList prev;
  prev.resize(s.key.size());
  for (size_t p = 0; p < s.key.size(); ++p) {
    prev.key[p] = s.key[p];
    prev.hist[p].shear_force_N = Vec3(s.shear_force_N[3 * p], s.shear_force_N[3 * p + 1], s.shear_force_N[3 * p + 2]);
    prev.hist[p].normal_plastic_m = s.plastic_m[p];
    prev.hist[p].bridge = s.flags[p] & 1;
    prev.hist[p].touching = (s.flags[p] >> 1) & 1;
    prev.hist[p].near_hard = (s.flags[p] >> 2) & 1;
  }
  // The counts of members near a hard limit that the stored evaluation made (the next one reads
  // them), from the restored flags.
  size_member_sums();
  std::fill(hard_members_now_.begin(), hard_members_now_.end(), 0u);
  const size_t M = fibre_geometry_.member_m.size();
  for (size_t p = 0; p < s.key.size(); ++p) {
    if (!prev.hist[p].near_hard) continue;
    const uint32_t ids[2] = {uint32_t(s.key[p] >> 32), uint32_t(s.key[p])};
    int slot = -1;
    const bool wall = is_wall(ids[1]), ma = is_member(ids[0]), mb = !wall && is_member(ids[1]);
    if (wall) slot = ma ? ClumpWallLaw::kHardSlot : -1;
    else if (ma && mb) slot = ClumpClumpLaw::kHardSlot;
    else if (ma || mb) slot = BallClumpLaw::kHardSlot;
    if (slot < 0) continue;
    for (const uint32_t id : ids)
      if (!is_wall(id) && is_member(id)) ++hard_members_now_[((id & ~kFibreBit) / M) * kHardSlots + size_t(slot)];
  }
  list_.pairs() = std::move(prev);
  // Rebuild at the restored positions: the merge carries these histories into the new list.
  update_members();
  rebuild(step_count_);
  forces_valid_ = false;
}

}  // namespace sfrscc::core
