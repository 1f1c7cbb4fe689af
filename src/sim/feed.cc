#include "sim/feed.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "core/walls.h"

namespace sfrscc::sim {

using core::Quat;
using core::Vec3;

bool SpawnZone::hits_element(const Vec3& x, double r, bool use_core) const {
  const Eigen::Vector3i c = cell_of(x, element_cell_);
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k) {
        auto it = elements_.find(key(c + Eigen::Vector3i(i, j, k)));
        if (it == elements_.end()) continue;
        for (const auto& e : it->second) {
          const double reach = r + (use_core ? e.core_m : e.outer_m);
          if ((e.x - x).squaredNorm() < reach * reach) return true;
        }
      }
  return false;
}

bool SpawnZone::hits_member(const Vec3& x, double reach) const {
  const int span = int(std::ceil(reach / cell_));
  const Eigen::Vector3i c = cell_of(x, cell_);
  for (int i = -span; i <= span; ++i)
    for (int j = -span; j <= span; ++j)
      for (int k = -span; k <= span; ++k) {
        auto it = members_.find(key(c + Eigen::Vector3i(i, j, k)));
        if (it == members_.end()) continue;
        for (const auto& m : it->second)
          if ((m - x).squaredNorm() < reach * reach) return true;
      }
  return false;
}

double element_grid_cell_m(const core::ElementSet& set) {
  if (set.outer_radius_m.empty()) return 0.01;
  return 2.0 * *std::max_element(set.outer_radius_m.begin(), set.outer_radius_m.end());
}

PackedBatch pack_batch(const BatchRequest& q, core::Rng& rng) {
  const core::ElementSet& set = *q.elements;
  const core::FibreGeometry& fg = *q.fibre;
  const double r_cyl = q.radius_m;
  if (q.order.empty()) {
    throw std::invalid_argument("scenario " + q.scenario_name + ": feed " + q.feed_name +
                                " has no elements to pack (the pour's volume and gradation give none)");
  }
  const Vec3 axis(q.axis_m.x(), q.axis_m.y(), 0.0);
  core::World pack(*q.config);
  pack.set_stop_request(q.stop);
  // Loose start: outer spheres at 30 % of the cylinder, drawn clear of each other (random
  // sequential addition), then settled under gravity to the bed's density (~0.59).
  const double area = core::kPi * r_cyl * r_cyl;
  double column_m = set.outer_volume_m3 / (area * 0.30);
  SpawnZone zone(4.0 * fg.sphere_radius_m, element_grid_cell_m(set));
  // A stop request is honoured in every long loop here, not only between settling blocks: the
  // placement of a large batch (a million elements) or the insertion of crowded fibres takes
  // minutes. Read every 256 elements or fibre attempts, a few ms apart at most.
  const auto stop_requested = [&] { return q.stop != nullptr && q.stop->load(std::memory_order_relaxed); };
  const auto stopped_batch = [] {
    PackedBatch stopped;
    stopped.stopped = true;
    return stopped;
  };
  for (size_t n = 0; n < q.order.size(); ++n) {
    if (n % 256 == 0 && stop_requested()) return stopped_batch();
    const size_t idx = q.order[n];
    const double R = set.outer_radius_m[idx];
    if (R >= r_cyl) {
      std::ostringstream msg;
      msg << "scenario " << q.scenario_name << ": inlet.radius_mm = " << r_cyl * 1e3
          << " mm is no wider than an element (outer radius " << R * 1e3 << " mm) for feed " << q.feed_name;
      throw std::invalid_argument(msg.str());
    }
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0 && attempt % 200 == 0) column_m *= 1.1;  // crowded: a taller column
      const double rr = (r_cyl - R) * std::sqrt(rng.uniform()), phi = rng.uniform(0, 2 * core::kPi);
      const Vec3 x = axis + Vec3(rr * std::cos(phi), rr * std::sin(phi), rng.uniform(R, std::max(column_m - R, R)));
      if (zone.hits_element(x, R, false)) continue;
      pack.add_element(x, set.core_radius_m[idx], R, set.mass_kg[idx]);
      zone.add_element(x, set.core_radius_m[idx], R);
      break;
    }
  }
  // The floor and the tube, once the column's height is known (nothing moved before).
  core::Frustum tube;
  tube.base_centre_m = axis;
  tube.base_radius_m = tube.top_radius_m = r_cyl;
  tube.height_m = 1.2 * column_m;
  pack.set_walls({core::Wall{Vec3::UnitZ(), 0.0}, core::frustum_wall(tube)});
  // Settled: at least 0.2 s, then the cast's own rest criterion (kinetic energy), within 5 s.
  pack.set_time_step(q.dt_s);
  const int block = std::max(1, int(std::lround(5e-3 / q.dt_s)));
  while (!pack.stop_requested() && pack.time_s() < 5.0 &&
         (pack.time_s() < 0.2 || pack.kinetic_energy_J() >= q.settle_kinetic_energy_J))
    pack.step(block);
  if (pack.stop_requested()) return stopped_batch();
  // Shifted with the batch's lowest point at base_z_m.
  const auto& P = pack.elements();
  double z_low = std::numeric_limits<double>::infinity(), z_high = -z_low;
  for (size_t e = 0; e < P.size(); ++e) {
    z_low = std::min(z_low, P.position_m[e].z() - P.outer_radius_m[e]);
    z_high = std::max(z_high, P.position_m[e].z() + P.outer_radius_m[e]);
  }
  const Vec3 lift(0, 0, q.base_z_m - z_low);
  PackedBatch out;
  out.top_z_m = q.base_z_m + (z_high - z_low);
  SpawnZone placed(4.0 * fg.sphere_radius_m, element_grid_cell_m(set));
  for (size_t e = 0; e < P.size(); ++e) {
    out.element_position_m.push_back(P.position_m[e] + lift);
    placed.add_element(P.position_m[e] + lift, P.core_radius_m[e], P.outer_radius_m[e]);
  }
  // Fibres in isotropic orientations at uniform random positions in the packed column, no wire
  // inside a core or touching another wire, every wire inside the cylinder and the column.
  // Each fibre's orientation is drawn once and only its position is redrawn until it fits: the
  // orientations are then exactly isotropic, whatever the crowding. Drawing both again on every
  // rejection would keep the orientations that fit more often, which the
  // column's floor, top and tube select differently (vertical by the tube, horizontal by the
  // floor and top): such a C3 batch reads mean |p_z| = 0.523 over 1,946 fibres (isotropic 0.500 +-
  // 0.0065), C1's 0.491 by a near cancellation. The walls still order the fibres next to them,
  // as a container does; only the mixture as a whole is isotropic.
  const double r_f = fg.sphere_radius_m;
  const double z0 = q.base_z_m + r_f, z1 = q.base_z_m + (z_high - z_low) - r_f;
  std::vector<Vec3> arm(fg.member_m.size()), trial(arm.size());
  constexpr int kAttemptsPerFibre = 20000;
  for (int placed_fibres = 0; placed_fibres < q.fibre_count; ++placed_fibres) {
    const Quat qf = rng.rotation();
    const core::Mat3 R = qf.toRotationMatrix();
    // The centroid's height range that keeps this orientation's wire in [z0, z1].
    double arm_low = 0, arm_high = 0;
    for (size_t k = 0; k < arm.size(); ++k) {
      arm[k] = R * fg.member_m[k];
      arm_low = std::min(arm_low, arm[k].z());
      arm_high = std::max(arm_high, arm[k].z());
    }
    const double zc0 = z0 - arm_low, zc1 = z1 - arm_high;
    bool done = false;
    for (int attempt = 0; attempt < kAttemptsPerFibre && !done && zc1 >= zc0; ++attempt) {
      if (attempt % 256 == 0 && stop_requested()) return stopped_batch();
      // The centroid (the wire's centre of mass) is the mean of its spheres, which sample the
      // wire at equal arc length, to within 0.4 um for the 4D wire: it lies in their hull, and a
      // centroid farther than r_cyl - r_f from the axis would leave a sphere outside.
      const double rr = (r_cyl - r_f) * std::sqrt(rng.uniform()), phi = rng.uniform(0, 2 * core::kPi);
      const Vec3 c = axis + Vec3(rr * std::cos(phi), rr * std::sin(phi), rng.uniform(zc0, zc1));
      bool free = true;
      for (size_t k = 0; k < arm.size() && free; ++k) {
        const Vec3 x = c + arm[k];
        trial[k] = x;
        const Vec3 radial(x.x() - axis.x(), x.y() - axis.y(), 0.0);
        free = radial.norm() <= r_cyl - r_f && !placed.hits_element(x, r_f, true) && !placed.hits_member(x, 2 * r_f);
      }
      if (!free) continue;
      out.fibre_position_m.push_back(c);
      out.fibre_orientation.push_back(qf);
      for (const auto& x : trial) placed.add_member(x);
      done = true;
    }
    if (!done) {
      std::ostringstream msg;
      msg << "scenario " << q.scenario_name << ": only " << placed_fibres << " of " << q.fibre_count
          << " fibres fit among the packed elements of a batch of inlet.radius_mm = " << r_cyl * 1e3 << " mm (feed "
          << q.feed_name << "): widen the inlet";
      throw std::invalid_argument(msg.str());
    }
  }
  return out;
}

TubeFeed::TubeFeed(const PackedBatch& batch, const std::vector<uint32_t>& order, const core::ElementSet& set,
                   const core::FibreGeometry& fibre, double radius_m, double stop_volume_m3,
                   const std::string& scenario_name)
    : radius_m_(radius_m), area_m2_(core::kPi * radius_m * radius_m) {
  const double stop_m = stop_volume_m3 / area_m2_;
  // The column's lowest layer, ordered by the floor it was packed on, is looser than its bulk
  // (a 40 mm tiny-scene column delivered 2-5 % less than rho V with it): the stream starts one
  // largest diameter up, in the bulk of the packing, and that layer is never poured. Its top is
  // loose too (the last layer on a rough surface): the bodies kept end one largest diameter
  // below the column's top.
  const double d_max = element_grid_cell_m(set), skip_m = d_max;
  const auto too_short = [&](double need_m) {
    std::ostringstream msg;
    msg << "scenario " << scenario_name << ": feed tube: the packed column is " << batch.top_z_m * 1e3
        << " mm high, the pour needs " << need_m * 1e3 << " mm (inlet.fill_excess or pour_volume_l too large for the"
        << " reserve the batch is drawn with)";
    return std::invalid_argument(msg.str());
  };
  if (batch.top_z_m < skip_m + stop_m + d_max) throw too_short(skip_m + stop_m + d_max);
  // Rising height, ties by the packing order (a total order: deterministic).
  std::vector<size_t> by_height(order.size());
  std::iota(by_height.begin(), by_height.end(), size_t(0));
  std::stable_sort(by_height.begin(), by_height.end(), [&](size_t a, size_t b) {
    return batch.element_position_m[a].z() < batch.element_position_m[b].z();
  });
  // A fibre is released by its highest member (the class comment): the fibres whose centroid
  // lies above the floor layer, in rising height of that member, ties by the packing order.
  std::vector<double> fibre_top_m(batch.fibre_position_m.size());
  std::vector<size_t> fibres;
  for (size_t f = 0; f < fibre_top_m.size(); ++f) {
    const core::Mat3 R = batch.fibre_orientation[f].toRotationMatrix();
    double arm_high = -std::numeric_limits<double>::infinity();
    for (const Vec3& m : fibre.member_m) arm_high = std::max(arm_high, (R * m).z());
    fibre_top_m[f] = batch.fibre_position_m[f].z() - skip_m + (fibre.member_m.empty() ? 0.0 : arm_high);
    if (batch.fibre_position_m[f].z() - skip_m >= 0) fibres.push_back(f);
  }
  std::stable_sort(fibres.begin(), fibres.end(), [&](size_t a, size_t b) { return fibre_top_m[a] < fibre_top_m[b]; });
  // rho_bulk and the solid fraction: the packing's own, away from the floor and the loose top,
  // in the middle half of the height the stop volume fills at the plug's geometry (stop_m).
  const double lo = 0.25 * stop_m, hi = 0.75 * stop_m, slab_m3 = area_m2_ * (hi - lo);
  double solid = 0, slab_mass = 0;
  for (size_t n : by_height) {
    const double zeta = batch.element_position_m[n].z() - skip_m;
    if (zeta < lo || zeta >= hi) continue;
    const double R = set.outer_radius_m[order[n]];
    solid += 4.0 / 3.0 * core::kPi * R * R * R;
    slab_mass += set.mass_kg[order[n]];
  }
  for (const Vec3& x : batch.fibre_position_m) {
    const double zeta = x.z() - skip_m;
    if (zeta >= lo && zeta < hi) slab_mass += fibre.mass_kg;
  }
  solid_fraction_ = solid / slab_m3;
  bulk_density_kg_per_m3_ = slab_mass / slab_m3;
  // Kept: elements and fibres merged by rising release height (an element's centre, a fibre's
  // highest member; an element first at a tie) while M_(k-1) + m_k / 2, the mass below a body
  // and half its own, is within the stop mass: the pour is the stop mass within half a body.
  // An element's own due mass mu_k counts the kept elements only (the fibres are metered by
  // what is released of them, TubeFeed::release).
  const double stop_kg = bulk_density_kg_per_m3_ * stop_volume_m3;
  std::vector<char> kept(order.size(), 0);
  size_t ie = 0, jf = 0;
  while (ie < by_height.size() && batch.element_position_m[by_height[ie]].z() - skip_m < 0) ++ie;
  double mass_below_kg = 0, highest_kept_m = 0, elements_below_kg = 0;
  bool reached = false;
  for (;;) {
    const double ze = ie < by_height.size() ? batch.element_position_m[by_height[ie]].z() - skip_m
                                            : std::numeric_limits<double>::infinity();
    const double zf = jf < fibres.size() ? fibre_top_m[fibres[jf]] : std::numeric_limits<double>::infinity();
    if (std::isinf(ze) && std::isinf(zf)) break;  // the column ran out below the stop mass
    const bool element = ze <= zf;
    const double zeta = element ? ze : zf;
    const double m = element ? set.mass_kg[order[by_height[ie]]] : fibre.mass_kg;
    const double due_kg = mass_below_kg + 0.5 * m;
    if (due_kg > stop_kg) {
      reached = true;
      break;
    }
    if (element) {
      const size_t n = by_height[ie++];
      kept[n] = 1;
      release_order_.push_back(order[n]);
      element_due_kg_.push_back(elements_below_kg + 0.5 * m);
      elements_below_kg += m;
      element_zeta_m_.push_back(zeta);
      element_offset_m_.push_back(batch.element_position_m[n] - Vec3(0, 0, skip_m));
    } else {
      const size_t f = fibres[jf++];
      fibre_zeta_m_.push_back(zeta);
      fibre_offset_m_.push_back(batch.fibre_position_m[f] - Vec3(0, 0, skip_m));
      fibre_orientation_.push_back(batch.fibre_orientation[f]);
    }
    highest_kept_m = zeta;
    mass_below_kg += m;
  }
  // A column looser than the reserve it was drawn with reaches the stop mass only in its loose
  // top layer, or not at all.
  if (!reached || skip_m + highest_kept_m + d_max > batch.top_z_m) throw too_short(skip_m + highest_kept_m + d_max);
  // Release order: the kept elements first (rising zeta), the skipped floor layer and the
  // reserve above the stop after.
  for (size_t n : by_height)
    if (!kept[n]) release_order_.push_back(order[n]);
  // The smoothed mass profiles on bins of b = w / 16, w the tube's diameter (the class comment),
  // from every body of the column above its poured bottom (kept or not, so that a profile does
  // not end at the stop): G_i = M(i b), the mass below i b; S_i the mean of G_j over
  // |j - i| <= 8 (the window shrunk symmetrically at the ends), kept non-decreasing. The
  // elements' alone (profile_kg_, for the advance) and with the fibres at their release height
  // (total_profile_kg_, for the column's speed).
  const double window_m = 2.0 * radius_m_;
  bin_m_ = window_m / 16.0;
  const size_t bins = size_t(std::ceil(std::max(batch.top_z_m - skip_m, bin_m_) / bin_m_)) + 1;
  std::vector<double> in_bin_kg(bins, 0.0);
  const auto add = [&](double zeta, double m) {
    if (zeta >= 0) in_bin_kg[std::min(bins - 1, size_t(std::ceil(zeta / bin_m_)))] += m;  // counted at the bin's top
  };
  for (size_t n = 0; n < order.size(); ++n) add(batch.element_position_m[n].z() - skip_m, set.mass_kg[order[n]]);
  const auto smoothed = [&](const std::vector<double>& in_bin) {
    std::vector<double> below(bins, 0.0), out(bins, 0.0);
    for (size_t i = 0; i < bins; ++i) below[i] = (i ? below[i - 1] : 0.0) + in_bin[i];
    constexpr size_t kHalfWindowBins = 8;
    for (size_t i = 0; i < bins; ++i) {
      const size_t k = std::min({kHalfWindowBins, i, bins - 1 - i});
      double sum = 0;
      for (size_t j = i - k; j <= i + k; ++j) sum += below[j];
      out[i] = std::max(i ? out[i - 1] : 0.0, sum / double(2 * k + 1));
    }
    return out;
  };
  profile_kg_ = smoothed(in_bin_kg);
  for (size_t f : fibres) add(fibre_top_m[f], fibre.mass_kg);
  total_profile_kg_ = smoothed(in_bin_kg);
}

double TubeFeed::travel_m(double m_kg) const {
  const double mean_kg_per_m = bulk_density_kg_per_m3_ * area_m2_;
  if (profile_kg_.empty() || !(mean_kg_per_m > 0)) return mean_kg_per_m > 0 ? m_kg / mean_kg_per_m : 0.0;
  // The first bin whose S exceeds m: d lies in the bin below it (none: S_0, the mass at the
  // poured bottom itself, exceeds m, and d = 0).
  const size_t i = size_t(std::upper_bound(profile_kg_.begin(), profile_kg_.end(), m_kg) - profile_kg_.begin());
  if (i == 0 || m_kg <= 0) return 0.0;
  if (i == profile_kg_.size()) return double(i - 1) * bin_m_ + (m_kg - profile_kg_.back()) / mean_kg_per_m;
  return (double(i - 1) + (m_kg - profile_kg_[i - 1]) / (profile_kg_[i] - profile_kg_[i - 1])) * bin_m_;
}

double TubeFeed::mass_per_height_kg_per_m(double d_m) const {
  const double mean_kg_per_m = bulk_density_kg_per_m3_ * area_m2_;
  const size_t i = d_m >= 0 ? size_t(d_m / bin_m_) : 0;
  if (total_profile_kg_.empty() || i + 1 >= total_profile_kg_.size()) return mean_kg_per_m;
  const double slope = (total_profile_kg_[i + 1] - total_profile_kg_[i]) / bin_m_;
  return slope > 0 ? slope : mean_kg_per_m;
}

void TubeFeed::release(double t_s, const InletControl& inlet, double height_m, const Eigen::Vector2d& footprint_m,
                       const core::ElementSet& set, core::World& world, size_t& elements_released,
                       int& fibres_released) const {
  // Metered by mass (the class comment): the elements' share of the scheduled mass is what the
  // fibres released leave of rho_bulk V(t); element k is due once it reaches mu_k, the column
  // has advanced d(t) = S^-1(that share), and a fibre is due once its highest member is below it.
  const double fibres_kg = double(fibres_released) * world.fibre_geometry().mass_kg;
  const double elements_kg = scheduled_mass_kg(t_s, inlet) - fibres_kg;
  const double d = travel_m(elements_kg);
  const auto element_due = [&](size_t k) { return element_due_kg_[k] <= elements_kg; };
  const bool elements_due = elements_released < element_zeta_m_.size() && element_due(elements_released);
  const bool fibres_due =
      size_t(fibres_released) < fibre_zeta_m_.size() && fibre_zeta_m_[size_t(fibres_released)] <= d;
  if (!elements_due && !fibres_due) return;
  const InletState now = inlet.state_at(t_s);
  Eigen::Vector2d c = now.centre_m;
  for (int a = 0; a < 2; ++a) c[a] = std::clamp(c[a], radius_m_, std::max(radius_m_, footprint_m[a] - radius_m_));
  // The column's speed u = rho_bulk Q / S'(d), the rate of d(t).
  const double u = bulk_density_kg_per_m3_ * now.effective_rate_m3_per_s() / mass_per_height_kg_per_m(d);
  const Vec3 v(now.velocity_m_per_s.x(), now.velocity_m_per_s.y(), -u);
  auto at = [&](const Vec3& offset) { return Vec3(c.x() + offset.x(), c.y() + offset.y(), height_m + offset.z() - d); };
  // The released bodies the ones due could meet: everything above the lowest pose due, less
  // the reach of a fibre or an element.
  const core::FibreGeometry& fg = world.fibre_geometry();
  const double r_f = fg.sphere_radius_m, d_max = element_grid_cell_m(set);
  double lowest_m = height_m;
  if (elements_due) lowest_m = std::min(lowest_m, height_m + element_zeta_m_[elements_released] - d);
  if (fibres_due) lowest_m = std::min(lowest_m, height_m + fibre_zeta_m_[size_t(fibres_released)] - d);
  const double z_min = lowest_m - 2.0 * std::max(fg.bounding_radius_m, 0.5 * d_max);
  SpawnZone zone(std::max(4.0 * r_f, 1e-4), d_max);
  const auto& E = world.elements();
  for (size_t e = 0; e < E.size(); ++e)
    if (E.position_m[e].z() > z_min) zone.add_element(E.position_m[e], E.core_radius_m[e], E.outer_radius_m[e]);
  const auto& F = world.fibres();
  const size_t M = fg.member_m.size();
  for (size_t f = 0; f < F.size(); ++f)
    if (F.position_m[f].z() > z_min - fg.bounding_radius_m)
      for (size_t k = 0; k < M; ++k) zone.add_member(F.member_position_m[f * M + k]);
  // A body leaves when it is clear of the bodies released before it (see the class comment),
  // or once it lags its crossing by the longer of a fibre and an element: a stream that has
  // piled up to the outlet must go on.
  const double max_lag_m = std::max(2.0 * fg.bounding_radius_m, d_max);
  while (elements_released < element_zeta_m_.size() && element_due(elements_released)) {
    const uint32_t idx = release_order_[elements_released];
    const Vec3 x = at(element_offset_m_[elements_released]);
    const double rc = set.core_radius_m[idx], R = set.outer_radius_m[idx];
    const bool clear = !zone.hits_member(x, rc + r_f) && !zone.hits_element(x, 0.5 * (R + rc), false);
    if (!clear && d - element_zeta_m_[elements_released] < max_lag_m) break;
    world.add_element(x, rc, R, set.mass_kg[idx], v);
    zone.add_element(x, rc, R);
    ++elements_released;
  }
  std::vector<Vec3> members(M);
  while (size_t(fibres_released) < fibre_zeta_m_.size() && fibre_zeta_m_[size_t(fibres_released)] <= d) {
    const size_t f = size_t(fibres_released);
    const Vec3 x = at(fibre_offset_m_[f]);
    const core::Mat3 R = fibre_orientation_[f].toRotationMatrix();
    bool clear = true;
    for (size_t k = 0; k < M; ++k) {
      members[k] = x + R * fg.member_m[k];
      if (zone.hits_element(members[k], r_f, true) || zone.hits_member(members[k], 2 * r_f)) clear = false;
    }
    if (!clear && d - fibre_zeta_m_[f] < max_lag_m) break;
    world.add_fibre(x, fibre_orientation_[f], v);
    for (const Vec3& m : members) zone.add_member(m);
    ++fibres_released;
  }
}

}  // namespace sfrscc::sim
