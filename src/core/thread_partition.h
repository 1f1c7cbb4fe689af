// The thread partition of the pair loop: which thread evaluates which pairs (the owners), and
// the gather of the spheres whose pairs cross between threads (the boundary). The partition
// changes only which thread computes what, never a result: every sphere sums its pairs in pair
// order for any thread count (PairList::owner_pairs).
#pragma once

#include <vector>

#include "core/bodies.h"
#include "core/pair_list.h"
#include "core/types.h"

namespace sfrscc::core {

// At each Verlet rebuild, for `threads` threads: the owners of every sphere (slabs of space
// along one axis, balanced by the estimated and measured work of the previous list `prev`),
// the owner lists of pairs and elements, and the boundary spheres with their gathered sides.
// One thread or a short list: no owners (the pair loop then adds every force directly).
void assign_owners(PairList& P, const PairList& prev, const std::vector<Vec3>& element_position_m,
                   const std::vector<Vec3>& member_position_m, int threads);

// Called by every thread of a team after its pair loop and the team's barrier, with owners:
// each boundary element's sum from its gather row in pair order, gravity first. Each owner
// gathers its own elements (its kick follows without a barrier).
void gather_boundary_on_team(PairList& P, ElementArrays& E, const Vec3& gravity_m_per_s2);
// A boundary fibre member's sums from its gather row in pair order (from zero; member_touched
// set if any pair was active), once every pair is evaluated: called by the fibre sums for the
// members of the fibre at hand, so that no barrier is needed between the two.
void gather_member_row(PairList& P, uint32_t member);

}  // namespace sfrscc::core
