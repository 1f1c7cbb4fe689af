#include "core/verlet_list.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <limits>

#include "core/broad_phase.h"
#include "core/pair_laws.h"
#include "core/thread_partition.h"
#include "core/world.h"

namespace sfrscc::core {

using sphere_id::classify;
using sphere_id::is_member;
using sphere_id::is_wall;
using sphere_id::kFibreBit;
using sphere_id::kWallBit;
using sphere_id::pair_key;

VerletList::VerletList(const WorldConfig& config)
    : config_(config), broad_phase_(std::make_unique<BroadPhase>()), pairs_(std::make_unique<PairList>()) {}

VerletList::~VerletList() = default;

void VerletList::add_element(uint32_t e, const Vec3& x, double rc, double ro) {
  ball_ball_pad_max_m_ = std::max(ball_ball_pad_max_m_, list_pad_m(config_, PairClass::kBallBall, rc, ro));
  // The box of the proxy is set at the first query; this one only registers it.
  const double r = ro + 0.5 * ball_ball_pad_max_m_ + 0.5 * config_.skin_m;
  broad_phase_->truncate(body_proxies_);  // a periodic world's images follow the bodies' proxies
  ++body_proxies_;
  element_proxy_.push_back(broad_phase_->add_proxy(ProxyTag::element(e), x.array() - r, x.array() + r));
  element_ref_m_.push_back(x);
  element_skin_m_.push_back(config_.skin_m);
  invalidate();
}

void VerletList::set_fibre_geometry(const FibreGeometry& g) {
  bounding_radius_m_ = g.bounding_radius_m;
  member_extent_m_ = Vec3::Zero();
  for (const auto& m : g.member_m) member_extent_m_ = member_extent_m_.cwiseMax(m.cwiseAbs());
}

void VerletList::add_fibre(uint32_t f, const Vec3& x, const Quat& q, size_t members) {
  const size_t C = size_t(config_.fibre_chunk_spheres);
  broad_phase_->truncate(body_proxies_);
  fibre_proxy_first_.push_back(broad_phase_->proxy_count());
  for (size_t c0 = 0, chunk = 0; c0 < members; c0 += C, ++chunk) {
    broad_phase_->add_proxy(ProxyTag::fibre_chunk(f, uint32_t(chunk)), x, x);
    ++body_proxies_;
  }
  fibre_ref_m_.push_back(x);
  fibre_ref_q_.push_back(q);
  fibre_skin_m_.push_back(config_.skin_m);
  invalidate();
}

double VerletList::element_interaction_radius(const ElementArrays& E, uint32_t e) const {
  // Two elements interact up to a centre distance R_i + R_j + the ball-ball pad (a bridge's
  // span): each carries half of the largest pad.
  return E.outer_radius_m[e] + 0.5 * ball_ball_pad_max_m_;
}

double VerletList::fibre_rotation_bound_m(const FibreArrays& F, size_t f, const Quat& q_ref) const {
  // Member k sits at X + R m_k, so relative to the centroid it has moved at most theta r_max,
  // and also at most sum_axis |(R - R_ref) e_axis| max_k |m_k,axis| (triangle inequality column
  // by column): a spin about the shaft moves the members by the hook offset times theta, not by
  // L/2 theta (with resolved spin the first bound alone rebuilt the list almost every other
  // step in B2).
  const Quat& q = F.orientation[f];
  const double w = std::min(1.0, std::abs((q_ref.conjugate() * q).w()));
  const double angle = 2.0 * std::acos(w);
  const Mat3 dR = q.toRotationMatrix() - q_ref.toRotationMatrix();
  const Vec3& ext = member_extent_m_;
  const double by_columns = dR.col(0).norm() * ext.x() + dR.col(1).norm() * ext.y() + dR.col(2).norm() * ext.z();
  return std::min(angle * bounding_radius_m_, by_columns);
}

bool VerletList::needs_rebuild(const ElementArrays& E, const FibreArrays& F, int64_t step) const {
  if (rebuild_needed_) return true;
  const Vec3 shift = frame_shift_m(step);
  const double shift_norm = shift.norm();
  double excess = -1;
  const long ne = long(E.size()), nf = long(F.size());
#pragma omp parallel for reduction(max : excess) schedule(static) if (ne > kParallelMin)
  for (long e = 0; e < ne; ++e) excess = std::max(excess, element_excess(E, size_t(e), shift, shift_norm));
#pragma omp parallel for reduction(max : excess) schedule(static) if (nf > kParallelMin)
  for (long f = 0; f < nf; ++f) excess = std::max(excess, fibre_excess(F, size_t(f), shift, shift_norm));
  return excess > 0;
}

// Half the smallest body skin: a wall pair is listed when the gap is below the body's full skin
// s_i (rebuild), the body moves at most s_i/2 and the wall at most skin_m/2 <= s_i/2.
bool VerletList::walls_moved_half_skin(const std::vector<Wall>& walls) const {
  for (size_t w = 0; w < walls.size(); ++w)
    if ((walls[w].displacement_m - wall_ref_m_[w]).norm() > 0.5 * config_.skin_m) return true;
  return false;
}

void VerletList::mark_walls(const std::vector<Wall>& walls) {
  for (size_t w = 0; w < walls.size(); ++w) wall_ref_m_[w] = walls[w].displacement_m;
}

// A sphere pair within reach now, gap < (s_a + s_b)/2 with this rebuild's skins, was within the
// grown boxes of the last query if each body moved less than its query reach minus half its new
// skin relative to the frame's displacement u since the query: a common translation by u
// changes no distance, and the sphere of radius r + s/2 around the body now, shifted by -u, lies
// inside the sphere of radius r + query reach around it then (and so in that box).
bool VerletList::broad_phase_still_valid(const ListBodies& b) const {
  const size_t ne = b.elements.size(), nf = b.fibres.size();
  if (!proxy_pairs_valid_ || element_query_m_.size() != ne || fibre_query_m_.size() != nf) return false;
  const Vec3 u = frame_origin_m_ - frame_at_query_m_;
  for (size_t e = 0; e < ne; ++e)
    if ((b.elements.position_m[e] - element_query_m_[e] - u).norm() + 0.5 * element_skin_m_[e] > element_query_reach_m_[e])
      return false;
  for (size_t f = 0; f < nf; ++f)
    if ((b.fibres.position_m[f] - fibre_query_m_[f] - u).norm() + fibre_rotation_bound_m(b.fibres, f, fibre_query_q_[f]) +
            0.5 * fibre_skin_m_[f] >
        fibre_query_reach_m_[f])
      return false;
  return true;
}

namespace {
// The median of one component over a list of vectors (the upper one of an even count).
double median_component(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + long(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}
}  // namespace

// The frame of the displacement tests from this rebuild on: the median velocity and the median
// acceleration (force / mass of the last evaluation; zero before the first) of the bodies,
// component by component, or rest. The median, not the mean: a batch falling as one block gets
// the block's motion, the bulk of a cast at rest beside a fast stream a frame at rest. Any frame
// keeps the list exact (element_excess); a good one only makes rebuilds rarer. Before the frame changes, its
// displacement since the last rebuild is added to the origin (for the broad-phase test).
void VerletList::set_frame(const ListBodies& b) {
  frame_origin_m_ += frame_shift_m(b.step);
  const auto& E = b.elements;
  const auto& F = b.fibres;
  const size_t n = E.size() + F.size();
  // Six medians (velocity and acceleration, three components), each of its own copy: on the
  // threads. nth_element's result is the value of rank n/2 whatever thread computes it.
  std::array<double, 6> med{};
#pragma omp parallel for schedule(dynamic, 1) if (long(n) > kParallelMin)
  for (int task = 0; task < 6; ++task) {
    const int k = task % 3;
    const bool accel = task >= 3;
    std::vector<double> c(n);
    for (size_t e = 0; e < E.size(); ++e) c[e] = accel ? E.force_N[e][k] / E.mass_kg[e] : E.velocity_m_per_s[e][k];
    for (size_t f = 0; f < F.size(); ++f)
      c[E.size() + f] = accel ? F.force_N[f][k] / b.fibre_geometry.mass_kg : F.velocity_m_per_s[f][k];
    med[size_t(task)] = median_component(c);
  }
  const Vec3 v_med(med[0], med[1], med[2]), a_med(med[3], med[4], med[5]);
  // The median frame or the frame at rest, whichever leaves the fastest body slower relative to
  // it (the rebuild interval of a fixed skin): two bodies closing on each other, or a few fast
  // bodies among a bulk at rest, keep the frame at rest.
  double fastest_at_rest = 0, fastest_in_median = 0;
  auto compare = [&](const Vec3& v) {
    fastest_at_rest = std::max(fastest_at_rest, v.squaredNorm());
    fastest_in_median = std::max(fastest_in_median, (v - v_med).squaredNorm());
  };
  for (const Vec3& v : E.velocity_m_per_s) compare(v);
  for (const Vec3& v : F.velocity_m_per_s) compare(v);
  const bool median = v_med.allFinite() && a_med.allFinite() && fastest_in_median < fastest_at_rest;
  frame_velocity_m_per_s_ = median ? v_med : Vec3::Zero();
  frame_acceleration_m_per_s2_ = median ? a_med : Vec3::Zero();
  frame_step0_ = b.step;
  frame_dt_s_ = b.dt_s;
}

// Per-body skins for this list (see WorldConfig::skin_m): the skin that keeps the list valid for
// skin_lookahead_steps at the body's present speed. A pair is listed when its gap is below
// (s_a + s_b)/2; neither body may then move more than half its skin before the next rebuild.
void VerletList::set_skins(const ListBodies& b) {
  const double s_min = config_.skin_m, s_max = std::max(config_.skin_max_m, s_min);
  const double lookahead_s = 2.0 * b.dt_s * config_.skin_lookahead_steps;
  auto adapt = [&](double speed_m_per_s) { return std::clamp(speed_m_per_s * lookahead_s, s_min, s_max); };
  const auto& E = b.elements;
  const auto& F = b.fibres;
  // The speed relative to the frame of the displacement tests (set_frame).
  const Vec3 v0 = frame_velocity_m_per_s_;
  element_wall_.resize(E.size());
  fibre_wall_.resize(F.size());
  element_wall_slack_m_.resize(E.size());
  fibre_wall_slack_m_.resize(F.size());
  const long ne = long(E.size()), nf = long(F.size());
#pragma omp parallel if (ne + nf > kParallelMin)
  {
#pragma omp for schedule(static) nowait
  for (long el = 0; el < ne; ++el) {
    const size_t e = size_t(el);
    element_skin_m_[e] = adapt((E.velocity_m_per_s[e] - v0).norm());
    element_ref_m_[e] = E.position_m[e];
  }
#pragma omp for schedule(static) nowait
  for (long fl = 0; fl < nf; ++fl) {
    const size_t f = size_t(fl);
    // Fastest member: |V| + |omega| r_max.
    fibre_skin_m_[f] =
        adapt((F.velocity_m_per_s[f] - v0).norm() + F.angular_velocity_rad_per_s[f].norm() * bounding_radius_m_);
    fibre_ref_m_[f] = F.position_m[f];
    fibre_ref_q_[f] = F.orientation[f];
  }
  }
}

// The broad phase: proxies, one per element and one per chunk of C fibre spheres, their AABBs
// grown by half the body's skin plus half the margin k * skin_m.
void VerletList::query_broad_phase(const ListBodies& b, double pad_cc, PhaseClock& clock, double& lap_s) {
  const auto& E = b.elements;
  const auto& F = b.fibres;
  const size_t ne = E.size(), nf = F.size();
  const size_t M = b.fibre_geometry.member_m.size();
  const double r_f = b.fibre_geometry.sphere_radius_m;
  const size_t C = size_t(config_.fibre_chunk_spheres);
  const double margin_m = 0.5 * std::max(0.0, config_.broad_phase_margin_skins) * config_.skin_m;
  element_query_m_.resize(ne);
  element_query_reach_m_.resize(ne);
  fibre_query_m_.resize(nf);
  fibre_query_q_.resize(nf);
  fibre_query_reach_m_.resize(nf);
  for (size_t e = 0; e < ne; ++e) {
    element_query_reach_m_[e] = 0.5 * element_skin_m_[e] + margin_m;
    const double r = element_interaction_radius(E, uint32_t(e)) + element_query_reach_m_[e];
    const Vec3& x = E.position_m[e];
    broad_phase_->set_aabb(element_proxy_[e], x.array() - r, x.array() + r);
    element_query_m_[e] = x;
  }
  for (size_t f = 0; f < nf; ++f) {
    // The box must hold every pair the narrow test lists: two wires interact through their
    // paste film from a centre distance 2 r_f + film, so each box carries half the film (else a
    // pair with a gap between the half skins and half skins + film would be missed until the
    // next rebuild, and its film force with it).
    fibre_query_reach_m_[f] = 0.5 * fibre_skin_m_[f] + margin_m;
    const double pad_m = r_f + fibre_query_reach_m_[f] + 0.5 * pad_cc;
    int handle = fibre_proxy_first_[f];
    for (size_t c0 = 0; c0 < M; c0 += C, ++handle) {
      Vec3 lo = F.member_position_m[f * M + c0], hi = lo;
      for (size_t k = c0; k < std::min(M, c0 + C); ++k) {
        lo = lo.cwiseMin(F.member_position_m[f * M + k]);
        hi = hi.cwiseMax(F.member_position_m[f * M + k]);
      }
      broad_phase_->set_aabb(handle, lo.array() - pad_m, hi.array() + pad_m);
    }
    fibre_query_m_[f] = F.position_m[f];
    fibre_query_q_[f] = F.orientation[f];
  }
  if (config_.periodic.any()) add_periodic_images();
  frame_at_query_m_ = frame_origin_m_;
  clock.part(RebuildPart::kBoxes, lap_s);
  broad_phase_->build_tree();
  clock.part(RebuildPart::kTreeBuild, lap_s);
  broad_phase_->find_pairs(proxy_pairs_);
  clock.part(RebuildPart::kTraversal, lap_s);
  proxy_pairs_valid_ = true;
}

// A periodic world (core/periodic.h): after the bodies' own proxies, an image of each box that
// comes within a box width of a periodic face, shifted by the box length, so that the pairs
// across the face overlap in the tree. The centres are inside the box (World wraps them before
// each rebuild).
void VerletList::add_periodic_images() {
  const PeriodicBox& box = config_.periodic;
  std::vector<std::pair<Vec3, Vec3>> boxes(static_cast<size_t>(body_proxies_));
  std::vector<uint64_t> tags(static_cast<size_t>(body_proxies_));
  double band_m = 0;
  for (int h = 0; h < body_proxies_; ++h) {
    boxes[size_t(h)] = broad_phase_->aabb(h);
    tags[size_t(h)] = broad_phase_->tag(h);
    band_m = std::max(band_m, (boxes[size_t(h)].second - boxes[size_t(h)].first).maxCoeff());
  }
  for (int i = 0; i < 3; ++i)
    if (box.periodic(i) && box.length_m[i] < 2.0 * band_m) {
      std::ostringstream msg;
      msg << "periodic box length " << box.length_m[i] << " m along axis " << i
          << " is below twice the widest broad-phase box (" << 2.0 * band_m
          << " m): a pair could then meet two images of one partner";
      throw std::invalid_argument(msg.str());
    }
  broad_phase_->truncate(body_proxies_);
  std::vector<Vec3> shifts;
  for (int h = 0; h < body_proxies_; ++h) {
    const auto& [lo, hi] = boxes[size_t(h)];
    box.image_shifts(lo, hi, band_m, shifts);
    for (const Vec3& s : shifts) broad_phase_->add_proxy(tags[size_t(h)] | ProxyTag::kImageBit, lo + s, hi + s);
  }
}

// The proxy pairs narrowed to sphere pairs within the skin (thread-local lists). In a periodic
// world the distances are minimum images (core/periodic.h), and an element pair may come from
// an image proxy with its bodies in either order.
PerThreadLists<uint64_t> VerletList::narrow_proxy_pairs(const ListBodies& b, double pad_bc, double pad_cc) const {
  const size_t M = b.fibre_geometry.member_m.size();
  const double r_f = b.fibre_geometry.sphere_radius_m;
  const size_t C = size_t(config_.fibre_chunk_spheres);
  const auto& SE = element_skin_m_;
  const auto& SF = fibre_skin_m_;
  const auto& X = b.elements.position_m;
  const auto& XM = b.fibres.member_position_m;
  const auto& proxy_pairs = proxy_pairs_;
  const PeriodicBox& box = config_.periodic;
  PerThreadLists<uint64_t> local = per_thread_lists<uint64_t>();
  const long npp = long(proxy_pairs.size());
#pragma omp parallel if (npp > kParallelMin)
  {
    auto& out = local[size_t(omp_get_thread_num())].value;
#pragma omp for schedule(dynamic, 64)
    for (long i = 0; i < npp; ++i) {
      const uint64_t ta = proxy_pairs[i].first, tb = proxy_pairs[i].second;
      const uint32_t ba = ProxyTag::body(ta), bb = ProxyTag::body(tb);
      if (!ProxyTag::is_fibre(ta) && !ProxyTag::is_fibre(tb)) {
        const double reach = element_interaction_radius(b.elements, ba) + element_interaction_radius(b.elements, bb) +
                             0.5 * (SE[ba] + SE[bb]);
        if (box.min_image(X[ba] - X[bb]).squaredNorm() < reach * reach)
          out.push_back(ba < bb ? pair_key(ba, bb) : pair_key(bb, ba));
      } else if (!ProxyTag::is_fibre(ta)) {
        const double reach = b.elements.outer_radius_m[ba] + r_f + pad_bc + 0.5 * (SE[ba] + SF[bb]);
        const size_t k0 = size_t(ProxyTag::chunk(tb)) * C, k1 = std::min(M, k0 + C);
        for (size_t k = k0; k < k1; ++k)
          if (box.min_image(X[ba] - XM[bb * M + k]).squaredNorm() < reach * reach)
            out.push_back(pair_key(ba, kFibreBit | uint32_t(bb * M + k)));
      } else {
        // Members of one fibre never interact: the broad phase drops such proxy pairs (its
        // collector, broad_phase.cc); checked again here so that none can reach the force loop.
        if (ba == bb) continue;
        const double reach = 2 * r_f + pad_cc + 0.5 * (SF[ba] + SF[bb]);
        const size_t a0 = size_t(ProxyTag::chunk(ta)) * C, a1 = std::min(M, a0 + C);
        const size_t b0 = size_t(ProxyTag::chunk(tb)) * C, b1 = std::min(M, b0 + C);
        for (size_t ka = a0; ka < a1; ++ka)
          for (size_t kb = b0; kb < b1; ++kb)
            if (box.min_image(XM[ba * M + ka] - XM[bb * M + kb]).squaredNorm() < reach * reach) {
              const uint32_t ia = kFibreBit | uint32_t(ba * M + ka), ib = kFibreBit | uint32_t(bb * M + kb);
              out.push_back(ia < ib ? pair_key(ia, ib) : pair_key(ib, ia));
            }
      }
    }
  }
  return local;
}

// Walls (planes, the slump cone): a direct distance test per sphere (no proxies needed), on the
// threads too (a C3 cast has 255k fibre spheres against five walls). The same pass sets each
// body's WallBound from the walls it is not listed with.
PerThreadLists<uint64_t> VerletList::wall_pairs(const ListBodies& b, double pad_bw, double pad_cw) {
  const size_t M = b.fibre_geometry.member_m.size();
  const double r_f = b.fibre_geometry.sphere_radius_m;
  const auto& X = b.elements.position_m;
  const auto& XM = b.fibres.member_position_m;
  const long ne = long(X.size()), nf = long(b.fibres.size());
  const double half_wall_m = 0.5 * config_.skin_m;  // how far a wall may move before a rebuild
  const double inf = std::numeric_limits<double>::infinity();
  // Per wall: the axis k of a plane with n = +-e_k (a unit normal with a component of 1 has no
  // other), whose gap n.(x - x_w) - c shrinks by -n_k d_k only; -1 for any other wall.
  std::vector<int> axis_of_wall(b.walls.size(), -1);
  for (size_t w = 0; w < b.walls.size(); ++w) {
    int k = 0;
    if (b.walls[w].shape == WallShape::kPlane && b.walls[w].normal.cwiseAbs().maxCoeff(&k) == 1.0) axis_of_wall[w] = k;
  }
  // One unlisted wall's room g' = gap - skin_m/2 (>= half the body's skin) into a body's bound.
  auto constrain = [&](WallBound& wb, size_t w, double gap_m) {
    const double room_m = gap_m - half_wall_m;
    wb.clear_m = std::min(wb.clear_m, room_m);
    const int k = axis_of_wall[w];
    if (k >= 0) {
      if (b.walls[w].normal[k] > 0) wb.lo_m[k] = std::max(wb.lo_m[k], -room_m);
      else wb.hi_m[k] = std::min(wb.hi_m[k], room_m);
    } else {
      // Any shape: the gap shrinks by at most |d| <= sqrt(3) max_k |d_k|.
      const double c = room_m / std::sqrt(3.0);
      wb.lo_m = wb.lo_m.cwiseMax(Vec3::Constant(-c));
      wb.hi_m = wb.hi_m.cwiseMin(Vec3::Constant(c));
    }
  };
  const WallBound open{Vec3::Constant(-inf), Vec3::Constant(inf), inf};
  PerThreadLists<uint64_t> wall_local = per_thread_lists<uint64_t>();
  const long nms = nf * long(M);
#pragma omp parallel if (ne + nms > kParallelMin)
  {
    auto& out = wall_local[size_t(omp_get_thread_num())].value;
#pragma omp for schedule(static) nowait
    for (long e = 0; e < ne; ++e) {
      WallBound wb = open;
      for (uint32_t w = 0; w < b.walls.size(); ++w) {
        const double gap_m = wall_distance_m(b.walls[w], X[e]) - b.elements.outer_radius_m[e] - pad_bw;
        if (gap_m < element_skin_m_[e]) out.push_back(pair_key(uint32_t(e), kWallBit | w));
        else constrain(wb, w, gap_m);
      }
      element_wall_[size_t(e)] = wb;
      element_wall_slack_m_[size_t(e)] = wb.clear_m - 0.5 * element_skin_m_[size_t(e)];
    }
#pragma omp for schedule(static) nowait
    for (long f = 0; f < nf; ++f) {
      WallBound wb = open;
      for (size_t k = 0; k < M; ++k) {
        const size_t s = size_t(f) * M + k;
        for (uint32_t w = 0; w < b.walls.size(); ++w) {
          const double gap_m = wall_distance_m(b.walls[w], XM[s]) - r_f - pad_cw;
          if (gap_m < fibre_skin_m_[size_t(f)]) out.push_back(pair_key(kFibreBit | uint32_t(s), kWallBit | w));
          else constrain(wb, w, gap_m);
        }
      }
      fibre_wall_[size_t(f)] = wb;
      fibre_wall_slack_m_[size_t(f)] = wb.clear_m - 0.5 * fibre_skin_m_[size_t(f)];
    }
  }
  return wall_local;
}

namespace {

// The sorted union of the lists: each sorted on a thread, then merged pairwise (no pair is in
// two lists, so this is the order std::sort of the concatenation would give).
std::vector<uint64_t> sorted_union(const PerThreadLists<uint64_t>& local, const PerThreadLists<uint64_t>& wall_local) {
  std::vector<uint64_t> keys, merged;
  std::vector<size_t> cut{0};
  for (const auto* lists : {&local, &wall_local})
    for (const auto& per_thread : *lists) {
      const auto& l = per_thread.value;
      keys.insert(keys.end(), l.begin(), l.end());
      cut.push_back(keys.size());
    }
  const long segments = long(cut.size()) - 1;
#pragma omp parallel for schedule(dynamic, 1) if (keys.size() > size_t(kParallelMin))
  for (long i = 0; i < segments; ++i) std::sort(keys.begin() + long(cut[i]), keys.begin() + long(cut[i + 1]));
  merged.resize(keys.size());
  while (cut.size() > 2) {
    std::vector<size_t> next_cut{0};
    const long pairs_of_segments = (long(cut.size()) - 1) / 2;  // a last odd segment is copied
#pragma omp parallel for schedule(dynamic, 1) if (keys.size() > size_t(kParallelMin))
    for (long i = 0; i < long(cut.size()) - 1; i += 2) {
      const auto k = keys.begin();
      if (size_t(i) + 2 < cut.size())
        std::merge(k + long(cut[i]), k + long(cut[i + 1]), k + long(cut[i + 1]), k + long(cut[i + 2]),
                   merged.begin() + long(cut[i]));
      else
        std::copy(k + long(cut[i]), k + long(cut[i + 1]), merged.begin() + long(cut[i]));
    }
    for (long i = 0; i < pairs_of_segments; ++i) next_cut.push_back(cut[size_t(2 * i + 2)]);
    if (cut.size() % 2 == 0) next_cut.push_back(cut.back());
    cut.swap(next_cut);
    keys.swap(merged);
  }
  return keys;
}

// Gather lists per element and per fibre member (CSR), in pair order (deterministic sums).
void build_gather_rows(PairList& next, const std::vector<uint64_t>& keys, size_t ne, size_t nm) {
  next.element_offset.assign(ne + 1, 0);
  next.member_offset.assign(nm + 1, 0);
  auto count = [&](uint32_t id) {
    if (is_wall(id)) return;
    if (is_member(id)) ++next.member_offset[(id & ~kFibreBit) + 1];
    else ++next.element_offset[id + 1];
  };
  for (uint64_t k : keys) {
    count(uint32_t(k >> 32));
    count(uint32_t(k));
  }
  for (size_t i = 0; i < ne; ++i) next.element_offset[i + 1] += next.element_offset[i];
  for (size_t i = 0; i < nm; ++i) next.member_offset[i + 1] += next.member_offset[i];
  next.element_entry.resize(next.element_offset[ne]);
  next.member_entry.resize(next.member_offset[nm]);
  std::vector<uint32_t> fill_e(next.element_offset.begin(), next.element_offset.end() - 1);
  std::vector<uint32_t> fill_m(next.member_offset.begin(), next.member_offset.end() - 1);
  for (size_t p = 0; p < keys.size(); ++p) {
    for (int side = 0; side < 2; ++side) {
      const uint32_t id = side == 0 ? uint32_t(keys[p] >> 32) : uint32_t(keys[p]);
      if (is_wall(id)) continue;
      if (is_member(id)) next.member_entry[fill_m[id & ~kFibreBit]++] = uint32_t(p * 2 + side);
      else next.element_entry[fill_e[id]++] = uint32_t(p * 2 + side);
    }
  }
}

}  // namespace

// Both lists sorted: a merge carries the histories, in one share of the new keys per thread
// (each starts in the old list at the first key not below its own first: a binary search).
// The ball-ball laws are numbered in key order, then resolved on the threads. Every entry gets
// the values of the one-pass merge; only who computes it differs.
void VerletList::carry_histories(const ListBodies& b, const std::vector<uint64_t>& keys, const PairList& prev,
                                 PairList& next) const {
  const auto& E = b.elements;
  const long n = long(keys.size());
  next.resize(keys.size());
#pragma omp parallel if (n > kParallelMin)
  {
    const long T = omp_get_num_threads(), t = omp_get_thread_num();
    const long i0 = n * t / T, i1 = n * (t + 1) / T;
    if (i0 < i1) {
      size_t j = size_t(std::lower_bound(prev.key.begin(), prev.key.end(), keys[size_t(i0)]) - prev.key.begin());
      for (long il = i0; il < i1; ++il) {
        const size_t i = size_t(il);
        next.key[i] = keys[i];
        next.cls[i] = classify(uint32_t(keys[i] >> 32), uint32_t(keys[i]));
        while (j < prev.size() && prev.key[j] < keys[i]) ++j;
        next.hist[i] = (j < prev.size() && prev.key[j] == keys[i]) ? prev.hist[j] : ContactHistory{};
        next.active[i] = 0;
      }
    }
  }
  // Ball-ball's Fig. 5 law, resolved per pair: numbered in key order, then resolved.
  uint32_t laws = 0;
  for (size_t i = 0; i < keys.size(); ++i)
    if (resolved_per_pair(config_.model, next.cls[i])) next.law[i] = laws++;
  if (laws == 0) return;
  next.ball_ball_law.resize(laws);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (long il = 0; il < n; ++il) {
    const size_t i = size_t(il);
    if (!resolved_per_pair(config_.model, next.cls[i])) continue;
    const uint32_t a = uint32_t(keys[i] >> 32), c = uint32_t(keys[i]);
    next.ball_ball_law[next.law[i]] = SixZoneLaw::resolve(config_.sfrscc.ball_ball, E.core_radius_m[a], E.outer_radius_m[a],
                                                          E.core_radius_m[c], E.outer_radius_m[c]);
  }
}

void VerletList::rebuild(const ListBodies& b, StepStats& stats, PhaseClock& clock) {
  const double start_s = clock.lap();
  double lap_s = start_s;
  const size_t ne = b.elements.size(), nm = b.fibres.size() * b.fibre_geometry.member_m.size();
  // How far beyond the surfaces each class's law acts (core/pair_laws.h: the paste films of the
  // fibre laws; ball-ball's bridge is in element_interaction_radius). The boxes carry half the
  // like pairs' pads; ball-clump's is 0 in every law (it acts inside the paste layer).
  const double pad_bc = list_pad_m(config_, PairClass::kBallClump), pad_cc = list_pad_m(config_, PairClass::kClumpClump);
  const double pad_bw = list_pad_m(config_, PairClass::kBallWall), pad_cw = list_pad_m(config_, PairClass::kClumpWall);
  // 1. The frame of the displacement tests and the skins of this list; the broad phase is
  // queried only when the last query's pairs no longer cover every pair within these skins.
  set_frame(b);
  set_skins(b);
  clock.part(RebuildPart::kFrameSkins, lap_s);
  const bool still_valid = broad_phase_still_valid(b);
  clock.part(RebuildPart::kValidity, lap_s);
  if (!still_valid) {
    query_broad_phase(b, pad_cc, clock, lap_s);
    ++stats.broad_phase_queries;
  }
  // 2. Sphere pairs within reach, sorted; 3. the histories carried over; 4. the gather rows;
  // 5. the owners of the thread partition.
  auto proxy_local = narrow_proxy_pairs(b, pad_bc, pad_cc);
  clock.part(RebuildPart::kNarrow, lap_s);
  auto wall_local = wall_pairs(b, pad_bw, pad_cw);
  clock.part(RebuildPart::kWalls, lap_s);
  std::vector<uint64_t> keys = sorted_union(proxy_local, wall_local);
  // Periodic: a pair may have been found through its real boxes and through an image, or
  // through both bodies' images: once in the list.
  if (config_.periodic.any()) keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  clock.part(RebuildPart::kSort, lap_s);
  PairList next;
  const PairList& prev = *pairs_;
  carry_histories(b, keys, prev, next);
  clock.part(RebuildPart::kHistories, lap_s);
  build_gather_rows(next, keys, ne, nm);
  clock.part(RebuildPart::kRows, lap_s);
  assign_owners(next, prev, b.elements.position_m, b.fibres.member_position_m, omp_get_max_threads());
  clock.part(RebuildPart::kPartition, lap_s);
  stats.boundary_spheres = next.boundary_elements.size() + next.boundary_members.size();
  // The member sums are scratch of every step: keep their storage (12 MB for the C3 cube)
  // instead of allocating it again after each rebuild.
  next.member_force_N.swap(pairs_->member_force_N);
  next.member_torque_N_m.swap(pairs_->member_torque_N_m);
  next.member_touched.swap(pairs_->member_touched);
  *pairs_ = std::move(next);
  rebuild_needed_ = false;
  ++stats.rebuilds;
  if (clock.on()) clock.add_rebuild(clock.lap() - start_s);
}

}  // namespace sfrscc::core
