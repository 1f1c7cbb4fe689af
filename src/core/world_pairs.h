// Internal: the Verlet pair list of World (structure of arrays, sorted by key).
#pragma once

#include <vector>

#include "core/contact_laws.h"
#include "core/world.h"

namespace sfrscc::core {

// Loops shorter than this run on one thread: a fork/join costs more than the work.
constexpr long kParallelMin = 256;

struct World::Pairs {
  // Key = (a << 32) | b with sphere ids a < b (elements < fibre members < walls).
  std::vector<uint64_t> key;
  std::vector<PairClass> cls;
  std::vector<ContactHistory> hist;
  std::vector<uint32_t> law;       // ball–ball: index into ball_ball_law
  std::vector<SixZoneLaw> ball_ball_law;
  // Outputs of the last evaluation (written by one thread per pair, gathered per body).
  std::vector<Vec3> force_on_a_N, torque_a_N_m, torque_b_N_m;
  std::vector<uint8_t> active;
  // Gather lists (CSR): entries are pair*2 + side (0: the pair's a, 1: its b).
  std::vector<uint32_t> element_offset, element_entry, member_offset, member_entry;
  // One thread: evaluate_pairs adds each pair's force to its bodies as it goes (in pair order,
  // the order of the gather lists, so the sums are bit-identical to the gather's) instead of
  // writing the per-pair outputs; fibre members collect theirs here, and a member's sum is valid
  // only where member_touched is set (zeroed at its first pair of the step).
  bool scattered = false;
  std::vector<Vec3> member_force_N, member_torque_N_m;
  std::vector<uint8_t> member_touched;

  size_t size() const { return key.size(); }
  void resize(size_t n) {
    key.resize(n);
    cls.resize(n);
    hist.resize(n);
    law.resize(n);
    force_on_a_N.resize(n);
    torque_a_N_m.resize(n);
    torque_b_N_m.resize(n);
    active.resize(n);
  }
};

}  // namespace sfrscc::core
