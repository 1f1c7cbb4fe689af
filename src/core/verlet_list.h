// The Verlet list of a World: the per-body skins, the broad phase with its cache of proxy pairs,
// the narrow test to sphere pairs, the carried contact histories and the gather rows. The reach
// of each pair class comes from the pair-law table (core/pair_laws.h: list_pad_m); the owners
// of the thread partition are assigned at each rebuild (core/thread_partition.h).
#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "core/bodies.h"
#include "core/fibre_geometry.h"
#include "core/pair_list.h"
#include "core/per_thread.h"
#include "core/types.h"
#include "core/walls.h"
#include "core/world_config.h"
#include "core/world_phases.h"

namespace sfrscc::core {

class BroadPhase;
struct StepStats;

// What the list reads of the world at a rebuild or a displacement test.
struct ListBodies {
  const ElementArrays& elements;
  const FibreArrays& fibres;
  const FibreGeometry& fibre_geometry;
  const std::vector<Wall>& walls;
  double dt_s;
  int64_t step;  // the step index of the positions (the reference frame's clock)
};

class VerletList {
 public:
  explicit VerletList(const WorldConfig& config);
  ~VerletList();
  VerletList(const VerletList&) = delete;
  VerletList& operator=(const VerletList&) = delete;

  PairList& pairs() { return *pairs_; }
  const PairList& pairs() const { return *pairs_; }

  // Bodies and walls as the world adds them (proxies, reference poses, the initial skin).
  void add_element(uint32_t e, const Vec3& position_m, double core_radius_m, double outer_radius_m);
  void set_fibre_geometry(const FibreGeometry& g);
  void add_fibre(uint32_t f, const Vec3& position_m, const Quat& orientation, size_t members);
  void add_wall(const Vec3& displacement_m) { wall_ref_m_.push_back(displacement_m); }
  void clear_walls() { wall_ref_m_.clear(); }
  // Bodies added or moved by hand: rebuild, with a new broad-phase query.
  void invalidate() {
    rebuild_needed_ = true;
    proxy_pairs_valid_ = false;
  }
  bool rebuild_needed() const { return rebuild_needed_; }

  // The displacement tests of the list (only the sign is used: > 0 when a rebuild is due).
  // Body pairs: a pair is listed while its gap is below the mean of its two skins, so it stays
  // valid while each body moved less than half its skin relative to one common frame u: the
  // gap of two bodies changes by at most |d_a - d_b| <= |d_a - u| + |d_b - u|, for any u. The
  // frame follows the bodies' median motion since the rebuild (frame_shift_m): a batch falling
  // as one block calls for no rebuild. Walls: the absolute displacement against each body's
  // clearance to the walls it is not listed with (wall_bounds_ok).
  // `shift_m` = frame_shift_m(step of the positions). A body within half its skin of the frame
  // moved at most half its skin + |u| in all; while that is below its clearance to the walls
  // (wall_slack_m_ > |u|: always when the frame is at rest) the walls need no test of their own.
  double element_excess(const ElementArrays& E, size_t e, const Vec3& shift_m, double shift_norm_m) const {
    const Vec3 d = E.position_m[e] - element_ref_m_[e];
    const double half_skin = 0.5 * element_skin_m_[e];
    const double relative = (d - shift_m).squaredNorm() - half_skin * half_skin;
    if (relative > 0 || shift_norm_m < element_wall_slack_m_[e]) return relative;
    return wall_bounds_ok(element_wall_[e], d, 0.0) ? relative : 1.0;
  }
  double fibre_excess(const FibreArrays& F, size_t f, const Vec3& shift_m, double shift_norm_m) const {
    const Vec3 d = F.position_m[f] - fibre_ref_m_[f];
    const double turn_m = fibre_rotation_bound_m(F, f, fibre_ref_q_[f]);
    const double relative = (d - shift_m).norm() + turn_m - 0.5 * fibre_skin_m_[f];
    if (relative > 0 || shift_norm_m < fibre_wall_slack_m_[f]) return relative;
    return wall_bounds_ok(fibre_wall_[f], d, turn_m) ? relative : 1.0;
  }
  // The common frame's displacement from the last rebuild to step `step`: v tau + a tau^2 / 2
  // with the bodies' median velocity and acceleration at the rebuild, tau = (step - step0) dt.
  Vec3 frame_shift_m(int64_t step) const {
    const double tau_s = double(step - frame_step0_) * frame_dt_s_;
    return tau_s * frame_velocity_m_per_s_ + (0.5 * tau_s * tau_s) * frame_acceleration_m_per_s2_;
  }
  // A rebuild is due: bodies added, or one moved half its skin.
  bool needs_rebuild(const ElementArrays& E, const FibreArrays& F, int64_t step) const;
  // A wall moved more than half the skin since the last rebuild (it may have come within reach
  // of bodies not in the list).
  bool walls_moved_half_skin(const std::vector<Wall>& walls) const;
  // The list for the bodies' present poses; the histories of pairs still listed are carried.
  // `clock` times the parts when on (World::set_phase_timing).
  void rebuild(const ListBodies& b, StepStats& stats, PhaseClock& clock);
  // The walls' displacements as the reference of walls_moved_half_skin.
  void mark_walls(const std::vector<Wall>& walls);

 private:
  // How far a body may move (absolute displacement d since the rebuild, plus up to `spread_m`
  // more for a fibre's members) before it could reach a wall it is not listed with. An unlisted
  // wall had a gap g >= the body's skin at the rebuild and may itself move skin_m / 2 before a
  // rebuild (walls_moved_half_skin), so g' = g - skin_m / 2 >= half the body's skin is left: d
  // is safe if |d| + spread < min g' (any wall shape: a distance changes by at most the
  // displacement), or if it lies in the box that the axis-aligned planes allow (an inward
  // normal +-e_k bounds only d_k: a block falling beside the mould's sides never nears them).
  struct WallBound {
    Vec3 lo_m, hi_m;  // the box of allowed d
    double clear_m;   // min g' over the unlisted walls
  };
  static bool wall_bounds_ok(const WallBound& w, const Vec3& d, double spread_m) {
    const double room_m = w.clear_m - spread_m;
    if (room_m > 0 && d.squaredNorm() < room_m * room_m) return true;
    return ((d.array() - spread_m) > w.lo_m.array()).all() && ((d.array() + spread_m) < w.hi_m.array()).all();
  }
  // The frame of the displacement tests for this rebuild (median velocity and acceleration).
  void set_frame(const ListBodies& b);
  double element_interaction_radius(const ElementArrays& E, uint32_t e) const;
  // Bound on how far any member of fibre f moved relative to its centroid since the
  // orientation q_ref (the rotation part of its displacement).
  double fibre_rotation_bound_m(const FibreArrays& F, size_t f, const Quat& q_ref) const;
  // True when the proxy pairs of the last broad-phase query still hold every pair within the
  // skins of this rebuild (WorldConfig::broad_phase_margin_skins).
  bool broad_phase_still_valid(const ListBodies& b) const;
  void set_skins(const ListBodies& b);
  void query_broad_phase(const ListBodies& b, double pad_cc_m, PhaseClock& clock, double& lap_s);
  void add_periodic_images();
  // The sphere pairs within reach: of the proxy pairs, and of the spheres and the walls; each
  // as one list per thread.
  PerThreadLists<uint64_t> narrow_proxy_pairs(const ListBodies& b, double pad_bc_m, double pad_cc_m) const;
  // Also sets each body's WallBound.
  PerThreadLists<uint64_t> wall_pairs(const ListBodies& b, double pad_bw_m, double pad_cw_m);
  // The new list with the histories of `prev` carried over and the ball-ball laws resolved.
  void carry_histories(const ListBodies& b, const std::vector<uint64_t>& keys, const PairList& prev, PairList& next) const;

  WorldConfig config_;
  std::unique_ptr<BroadPhase> broad_phase_;
  std::vector<int> element_proxy_, fibre_proxy_first_;
  int body_proxies_ = 0;  // the bodies' own proxies; a periodic world's images follow them
  std::unique_ptr<PairList> pairs_;
  std::vector<Vec3> element_ref_m_, fibre_ref_m_;
  std::vector<Quat> fibre_ref_q_;
  std::vector<double> element_skin_m_, fibre_skin_m_;  // per-body skin of the current list
  std::vector<WallBound> element_wall_, fibre_wall_;
  std::vector<double> element_wall_slack_m_, fibre_wall_slack_m_;  // clear_m - half the skin (>= 0)
  // The frame of the displacement tests (frame_shift_m), and its displacement accumulated over
  // the rebuilds up to the last one (frame_origin_m_) and up to the last broad-phase query.
  Vec3 frame_velocity_m_per_s_ = Vec3::Zero(), frame_acceleration_m_per_s2_ = Vec3::Zero();
  int64_t frame_step0_ = 0;
  double frame_dt_s_ = 0;
  Vec3 frame_origin_m_ = Vec3::Zero(), frame_at_query_m_ = Vec3::Zero();
  // The last broad-phase query: its proxy pairs, the poses it saw, and per body the reach it
  // allowed beyond the interaction radius (half skin plus half margin).
  std::vector<std::pair<uint64_t, uint64_t>> proxy_pairs_;
  bool proxy_pairs_valid_ = false;
  std::vector<Vec3> element_query_m_, fibre_query_m_;
  std::vector<Quat> fibre_query_q_;
  std::vector<double> element_query_reach_m_, fibre_query_reach_m_;
  Vec3 member_extent_m_ = Vec3::Zero();  // max_k |m_k| per body axis
  double bounding_radius_m_ = 0;         // of the fibre: max_k |m_k| + wire radius
  double ball_ball_pad_max_m_ = 0;       // largest list_pad_m of ball-ball over the elements
  std::vector<Vec3> wall_ref_m_;         // wall displacement at the last rebuild
  bool rebuild_needed_ = true;
};

}  // namespace sfrscc::core
