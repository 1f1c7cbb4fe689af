// Internal: the Verlet pair list of World (structure of arrays, sorted by key), with what the
// thread partition (core/thread_partition.h) adds to it, and the sphere ids of its keys.
#pragma once

#include <omp.h>

#include <cstdint>
#include <vector>

#include "core/contact_laws.h"
#include "core/types.h"

namespace sfrscc::core {

// Loops shorter than this run on one thread: a fork/join costs more than the work.
constexpr long kParallelMin = 256;

// Sphere ids (pair keys): an element is its index; a fibre member sets kFibreBit over its index
// f * members + k; a wall sets kWallBit over its index. So a < b puts elements before members
// before walls.
namespace sphere_id {
constexpr uint32_t kFibreBit = 0x80000000u;
constexpr uint32_t kWallBit = 0xC0000000u;
inline bool is_wall(uint32_t id) { return (id & kWallBit) == kWallBit; }
inline bool is_member(uint32_t id) { return (id & kWallBit) == kFibreBit; }
inline uint64_t pair_key(uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; }
// The pair class of two sphere ids, a < b: an element is always a, a wall always b.
inline PairClass classify(uint32_t a, uint32_t b) {
  if (is_wall(b)) return is_member(a) ? PairClass::kClumpWall : PairClass::kBallWall;
  if (is_member(a)) return PairClass::kClumpClump;
  return is_member(b) ? PairClass::kBallClump : PairClass::kBallBall;
}
}  // namespace sphere_id

struct PairList {
  // Key = (a << 32) | b with sphere ids a < b (elements < fibre members < walls).
  std::vector<uint64_t> key;
  std::vector<PairClass> cls;
  std::vector<ContactHistory> hist;
  std::vector<uint32_t> law;       // ball–ball: index into ball_ball_law
  std::vector<SixZoneLaw> ball_ball_law;
  // Per-pair outputs of the last evaluation, written only for pairs with a side in gathered_side
  // (below) and read by the gather of that side's sphere.
  std::vector<Vec3> force_on_a_N, torque_a_N_m, torque_b_N_m;
  std::vector<uint8_t> active;
  // Gather lists (CSR): entries are pair*2 + side (0: the pair's a, 1: its b).
  std::vector<uint32_t> element_offset, element_entry, member_offset, member_entry;
  // Owners (core/thread_partition.h, at each rebuild). With T > 1 threads each sphere (element, fibre member) is
  // owned by one of T slabs of space, and owner_pairs[o] lists, in pair order, the pairs whose a
  // is owned by o; thread o evaluates them and adds each force straight to the spheres it owns.
  // A sphere with a partner of another owner is a boundary sphere: its pairs write the per-pair
  // outputs instead (gathered_side bit 0: the a side, bit 1: the b side), and its sums are
  // gathered from its CSR row after the loop. Either way every sphere sums its pairs in pair
  // order, so the result does not depend on the thread count. One thread: no owners, no
  // boundary, every force added in the pair loop.
  std::vector<std::vector<uint32_t>> owner_pairs;
  std::vector<uint8_t> gathered_side;
  std::vector<uint32_t> boundary_elements, boundary_members;
  // Per fibre member (with owners): 1 for a boundary member, whose sums the fibre sums gather
  // from its row (gather_member_row) before they add the fibre's members.
  std::vector<uint8_t> member_boundary;
  // The elements of each owner, ascending: the kick and the drift move each element on the
  // thread that evaluates its pairs, so that its data stay in that core's cache.
  std::vector<std::vector<uint32_t>> owner_elements;
  std::vector<std::vector<uint32_t>> owner_boundary_elements;  // of those, the boundary ones
  // The cut (axis, owner_cut_m: the T - 1 slab boundaries), the estimated work of each owner,
  // and the seconds its pair loop took since: the next rebuild's cut corrects the work model by
  // the measured cost per unit of work (assign_owners).
  int owner_axis = -1;
  std::vector<double> owner_cut_m, owner_work, owner_seconds;
  // Fibre members' sums for the fibre sums (gather_forces); valid only where member_touched is
  // set (zeroed at the member's first pair of the step).
  std::vector<Vec3> member_force_N, member_torque_N_m;
  std::vector<uint8_t> member_touched;

  size_t size() const { return key.size(); }

  // Called by every thread of a team: body(e) for this thread's elements, those of its owners
  // (so that an element's data stay in the cache of the core that evaluates its pairs), or a
  // static share of all ne elements when there are no owners. No barrier at the end.
  template <class Body>
  void for_own_elements(long ne, Body&& body) const {
    if (owner_elements.empty()) {
#pragma omp for schedule(static) nowait
      for (long e = 0; e < ne; ++e) body(size_t(e));
      return;
    }
    const int lists = int(owner_elements.size());
    for (int o = omp_get_thread_num(); o < lists; o += omp_get_num_threads())
      for (const uint32_t e : owner_elements[size_t(o)]) body(size_t(e));
  }
  void resize(size_t n) {
    key.resize(n);
    cls.resize(n);
    hist.resize(n);
    law.resize(n);
    force_on_a_N.resize(n);
    torque_a_N_m.resize(n);
    torque_b_N_m.resize(n);
    active.resize(n);
    gathered_side.resize(n);
  }
};

}  // namespace sfrscc::core
