#include "core/thread_partition.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace sfrscc::core {

using sphere_id::is_member;
using sphere_id::is_wall;
using sphere_id::kFibreBit;

namespace {

// The owners (PairList::owner_pairs): T slabs of space, cut where the estimated work of
// the pairs owned so far reaches t/T of the total. A pair's work is counted at its a sphere (its
// owner): 1 for a listed pair, 4 for one touching at the last step (a contact costs several
// apart tests). Cuts on a histogram of 4,096 bins: O(pairs), deterministic.
//
// The work model is corrected by measurement: with the previous list's cut along the same axis
// and its loops timed, a bin's work is scaled by the measured seconds per unit of work of the
// owner it had then (square root: half the correction at a time, against oscillation; within
// [0.5, 2]). The pair classes cost differently (a C3 cast's two threads were idle 9 % of the
// time at a barrier with the unit model alone). The cut changes only which thread computes
// what, never a result.
//
// The axis: of x, y and z, the one with the fewest boundary spheres plus owner changes along
// the pair list and along the element arrays. A change of owner between neighbouring entries
// puts both threads' data in one cache line, which then moves between the cores at every step:
// on B1b (elements numbered x fastest) slabs along x made two threads 25 % slower than slabs
// along y or z.
// The spheres of a pair list as one index range: elements [0, ne), then fibre members.
struct Spheres {
  const std::vector<Vec3>& X;
  const std::vector<Vec3>& XM;
  size_t ne, ns;
  size_t of(uint32_t id) const { return is_member(id) ? ne + (id & ~kFibreBit) : size_t(id); }
  const Vec3& position(size_t i) const { return i < ne ? X[i] : XM[i - ne]; }
};

// One axis's cut: the slab boundaries, each owner's estimated work, each sphere's owner and
// boundary flag, and its score (boundary spheres plus owner changes along the pair list and the
// element arrays).
struct AxisCut {
  std::vector<double> cut_m, owner_work;
  std::vector<uint8_t> owner_of, boundary;
  size_t score = std::numeric_limits<size_t>::max();
};

constexpr int kBins = 4096;

// The work of each bin along `axis` (pairs counted at their a sphere), scaled by the previous
// list's measured cost per unit of work where it was cut along the same axis.
std::vector<double> bin_work(const PairList& P, const PairList& prev, const Spheres& S, const std::vector<double>& pair_work,
                             int axis, const Vec3& lo, double per_m, int T, std::vector<uint16_t>& sphere_bin) {
  for (size_t i = 0; i < S.ne + S.ns; ++i) {
    const double u = (S.position(i)[axis] - lo[axis]) * per_m;  // in [0, kBins]
    sphere_bin[i] = uint16_t(u < kBins ? int(u) : kBins - 1);
  }
  std::vector<double> work(kBins, 0.0);
  const size_t np = P.size();
  for (size_t p = 0; p < np; ++p) work[sphere_bin[S.of(uint32_t(P.key[p] >> 32))]] += pair_work[p];
  const bool measured = prev.owner_axis == axis && int(prev.owner_seconds.size()) == T &&
                        *std::min_element(prev.owner_seconds.begin(), prev.owner_seconds.end()) > 0;
  if (!measured) return work;
  std::vector<double> scale(size_t(T), 1.0);
  double mean = 0;
  for (int o = 0; o < T; ++o) mean += prev.owner_seconds[o] / std::max(prev.owner_work[o], 1.0) / T;
  for (int o = 0; o < T; ++o)
    scale[o] = std::clamp(std::sqrt(prev.owner_seconds[o] / std::max(prev.owner_work[o], 1.0) / mean), 0.5, 2.0);
  for (int b = 0; b < kBins; ++b) {
    const double x_m = lo[axis] + (b + 0.5) / per_m;
    const int o = int(std::upper_bound(prev.owner_cut_m.begin(), prev.owner_cut_m.end(), x_m) - prev.owner_cut_m.begin());
    work[b] *= scale[o];
  }
  return work;
}

AxisCut cut_along(const PairList& P, const PairList& prev, const Spheres& S, const std::vector<double>& pair_work, int axis,
                  const Vec3& lo, const Vec3& hi, int T) {
  AxisCut c;
  const double extent_m = hi[axis] - lo[axis];
  if (!(extent_m > 0)) return c;
  const double per_m = kBins / extent_m;
  std::vector<uint16_t> sphere_bin(S.ne + S.ns);
  const std::vector<double> work = bin_work(P, prev, S, pair_work, axis, lo, per_m, T, sphere_bin);
  double total_axis = 0;
  for (int b = 0; b < kBins; ++b) total_axis += work[b];
  std::vector<uint8_t> owner_of_bin(kBins);
  c.owner_work.assign(size_t(T), 0.0);
  double cum = 0;
  int owner = 0;
  for (int b = 0; b < kBins; ++b) {
    owner_of_bin[b] = uint8_t(owner);
    c.owner_work[owner] += work[b];
    cum += work[b];
    while (owner + 1 < T && cum >= total_axis * double(owner + 1) / T) {
      ++owner;
      c.cut_m.push_back(lo[axis] + (b + 1) / per_m);
    }
  }
  while (int(c.cut_m.size()) < T - 1) c.cut_m.push_back(hi[axis]);
  c.owner_of.resize(S.ne + S.ns);
  c.boundary.assign(S.ne + S.ns, uint8_t(0));
  for (size_t i = 0; i < S.ne + S.ns; ++i) c.owner_of[i] = owner_of_bin[sphere_bin[i]];
  size_t changes = 0;
  const size_t np = P.size();
  for (size_t p = 0; p < np; ++p) {
    const size_t sa = S.of(uint32_t(P.key[p] >> 32));
    if (p > 0 && c.owner_of[sa] != c.owner_of[S.of(uint32_t(P.key[p - 1] >> 32))]) ++changes;
    const uint32_t b = uint32_t(P.key[p]);
    if (is_wall(b)) continue;
    const size_t sb = S.of(b);
    if (c.owner_of[sa] != c.owner_of[sb]) c.boundary[sa] = c.boundary[sb] = 1;
  }
  for (size_t i = 1; i < S.ne + S.ns; ++i) changes += c.owner_of[i] != c.owner_of[i - 1];
  c.score = changes + size_t(std::count(c.boundary.begin(), c.boundary.end(), uint8_t(1)));
  return c;
}

void clear_owners(PairList& P) {
  P.owner_pairs.clear();
  P.owner_elements.clear();
  P.owner_boundary_elements.clear();
  P.owner_axis = -1;
  P.owner_cut_m.clear();
  P.owner_work.clear();
  P.owner_seconds.clear();
  P.boundary_elements.clear();
  P.boundary_members.clear();
  P.member_boundary.clear();
  std::fill(P.gathered_side.begin(), P.gathered_side.end(), uint8_t(0));
}

}  // namespace

void assign_owners(PairList& P, const PairList& prev, const std::vector<Vec3>& X, const std::vector<Vec3>& XM, int threads) {
  clear_owners(P);
  const size_t np = P.size();
  if (threads < 2 || long(np) <= kParallelMin) return;
  const Spheres S{X, XM, X.size(), XM.size()};
  const size_t ne = S.ne, ns = S.ns;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto* xs : {&X, &XM})
    for (const Vec3& x : *xs) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
  if (!(hi - lo).allFinite()) return;  // check_finite reports the bad state
  std::vector<double> pair_work(np);
  for (size_t p = 0; p < np; ++p) pair_work[p] = P.hist[p].touching ? 4.0 : 1.0;
  const int T = std::min(threads, 255);
  // The three axes' cuts are independent: one per thread; the best as in axis order.
  std::array<AxisCut, 3> cuts;
#pragma omp parallel for schedule(dynamic, 1)
  for (int axis = 0; axis < 3; ++axis) cuts[size_t(axis)] = cut_along(P, prev, S, pair_work, axis, lo, hi, T);
  AxisCut best;
  for (int axis = 0; axis < 3; ++axis)
    if (cuts[size_t(axis)].score < best.score) {
      best = std::move(cuts[size_t(axis)]);
      P.owner_axis = axis;
    }
  if (best.owner_of.empty()) return;  // all spheres at one point
  P.owner_cut_m = best.cut_m;
  P.owner_work = best.owner_work;
  P.owner_seconds.assign(size_t(T), 0.0);
  P.owner_pairs.assign(size_t(T), {});
  for (size_t p = 0; p < np; ++p) {
    const uint32_t b = uint32_t(P.key[p]);
    const size_t sa = S.of(uint32_t(P.key[p] >> 32));
    P.gathered_side[p] = uint8_t(best.boundary[sa] | (!is_wall(b) && best.boundary[S.of(b)] ? 2 : 0));
    P.owner_pairs[best.owner_of[sa]].push_back(uint32_t(p));
  }
  P.owner_elements.assign(size_t(T), {});
  P.owner_boundary_elements.assign(size_t(T), {});
  for (size_t e = 0; e < ne; ++e) {
    P.owner_elements[best.owner_of[e]].push_back(uint32_t(e));
    if (best.boundary[e]) {
      P.boundary_elements.push_back(uint32_t(e));
      P.owner_boundary_elements[best.owner_of[e]].push_back(uint32_t(e));
    }
  }
  P.member_boundary.assign(ns, uint8_t(0));
  for (size_t s = 0; s < ns; ++s)
    if (best.boundary[ne + s]) {
      P.boundary_members.push_back(uint32_t(s));
      P.member_boundary[s] = 1;
    }
}

namespace {
// Adds the active pairs of one sphere's gather list (CSR row `row`) to f and t, in pair order,
// with the operations of the pair loop's direct scatter (core/world_forces.cc); false if none
// was active. An inactive pair's outputs are stale (not written while apart).
bool add_row(const PairList& P, const std::vector<uint32_t>& offset, const std::vector<uint32_t>& entry, size_t row,
             Vec3& f, Vec3& t) {
  bool any = false;
  for (uint32_t i = offset[row]; i < offset[row + 1]; ++i) {
    const uint32_t p = entry[i] >> 1;
    if (!P.active[p]) continue;
    any = true;
    if (entry[i] & 1) {
      f -= P.force_on_a_N[p];
      t += P.torque_b_N_m[p];
    } else {
      f += P.force_on_a_N[p];
      t += P.torque_a_N_m[p];
    }
  }
  return any;
}
}  // namespace

void gather_boundary_on_team(PairList& P, ElementArrays& E, const Vec3& g) {
  const int lists = int(P.owner_pairs.size());
  for (int o = omp_get_thread_num(); o < lists; o += omp_get_num_threads())
    for (const uint32_t e : P.owner_boundary_elements[size_t(o)]) {
      Vec3 f = E.mass_kg[e] * g, t = Vec3::Zero();
      add_row(P, P.element_offset, P.element_entry, e, f, t);
      E.force_N[e] = f;
      E.torque_N_m[e] = t;
    }
}

void gather_member_row(PairList& P, uint32_t s) {
  Vec3 f = Vec3::Zero(), t = Vec3::Zero();
  P.member_touched[s] = add_row(P, P.member_offset, P.member_entry, s, f, t);
  P.member_force_N[s] = f;
  P.member_torque_N_m[s] = t;
}

}  // namespace sfrscc::core
