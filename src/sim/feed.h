// How packed concrete enters a cast: the batch packed at rest at its own density (shared by the
// feeds packed_batch and tube, io/scenario.h InletFeed), and the tube feed that carries such a
// packed column down through the inlet's outlet at the scheduled rate.
#pragma once

#include <atomic>

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "core/fibre_geometry.h"
#include "core/mix.h"
#include "core/random.h"
#include "core/types.h"
#include "core/world.h"
#include "sim/inlet_control.h"

namespace sfrscc::sim {

// Bodies near a place where fresh concrete is put, for the overlap tests: elements in a grid of
// cells at least the largest outer diameter, fibre member spheres in a finer hash grid.
class SpawnZone {
 public:
  // cell_m: of the member grid; element_cell_m: of the element grid, at least the largest outer
  // diameter, so that an element overlapping a sphere no larger than itself lies in the 27 cells
  // around the sphere's centre.
  SpawnZone(double cell_m, double element_cell_m) : cell_(cell_m), element_cell_(element_cell_m) {}
  void add_element(const core::Vec3& x, double core_m, double outer_m) {
    elements_[key(cell_of(x, element_cell_))].push_back({x, core_m, outer_m});
  }
  void add_member(const core::Vec3& x) { members_[key(cell_of(x, cell_))].push_back(x); }
  // A sphere of radius r (at most the largest element radius) at x overlaps an element's outer
  // surface (use_core: its core).
  bool hits_element(const core::Vec3& x, double r, bool use_core) const;
  // A member sphere centre lies closer than `reach` to x.
  bool hits_member(const core::Vec3& x, double reach) const;

 private:
  struct Element {
    core::Vec3 x;
    double core_m, outer_m;
  };
  static Eigen::Vector3i cell_of(const core::Vec3& x, double cell) {
    return Eigen::Vector3i(int(std::floor(x.x() / cell)), int(std::floor(x.y() / cell)), int(std::floor(x.z() / cell)));
  }
  static int64_t key(const Eigen::Vector3i& c) {
    return (int64_t(c.x()) * 73856093) ^ (int64_t(c.y()) * 19349663) ^ (int64_t(c.z()) * 83492791);
  }
  double cell_, element_cell_;
  std::unordered_map<int64_t, std::vector<Element>> elements_;
  std::unordered_map<int64_t, std::vector<core::Vec3>> members_;
};

// The element cell of a SpawnZone: the largest outer diameter of the set (any positive size
// when there are no elements: the grid then stays empty).
double element_grid_cell_m(const core::ElementSet& set);

// What a batch is packed from and where.
struct BatchRequest {
  std::string scenario_name, feed_name;  // for messages
  const core::WorldConfig* config = nullptr;  // the cast's contact laws
  const core::ElementSet* elements = nullptr;
  std::vector<uint32_t> order;               // element indices, in the order they are placed
  const core::FibreGeometry* fibre = nullptr;
  int fibre_count = 0;
  core::Vec3 axis_m = core::Vec3::Zero();    // the cylinder's axis (x, y; z ignored)
  double radius_m = 0;
  double base_z_m = 0;                       // the packed batch's lowest point ends here
  double dt_s = 0;
  double settle_kinetic_energy_J = 0;
  const std::atomic<bool>* stop = nullptr;   // a stop request abandons the packing (PackedBatch::stopped)
};

// The batch packed at rest: element n of request.order at element_position_m[n], the fibres'
// poses. Elements: loose in the cylinder (30 % solid), settled under gravity on a floor in the
// tube to the bed's density, shifted so that the lowest point lies at base_z_m. Fibres: each
// orientation drawn once (isotropic, rng.rotation) and only its position redrawn until the wire
// lies in the cylinder and the column, inside no core, touching no other wire. Drawn from rng
// alone, so a scenario and seed give the same batch at any thread count. Throws
// std::invalid_argument naming inlet.radius_mm when an element is no narrower than the cylinder
// or the fibres do not fit.
struct PackedBatch {
  std::vector<core::Vec3> element_position_m;
  std::vector<core::Vec3> fibre_position_m;
  std::vector<core::Quat> fibre_orientation;
  double top_z_m = 0;  // the highest element point
  bool stopped = false;  // a stop request came while packing: nothing else is filled in
};
PackedBatch pack_batch(const BatchRequest& request, core::Rng& rng);

// inlet.feed tube. The batch packed in a tube of the outlet's radius stands on the outlet
// plane (height h) and is carried down through it, metered by mass: the inlet's delivered
// volume V(t) (InletControl::poured_volume_m3) calls for the mass rho_bulk V(t), rho_bulk the
// packing's bulk density (bulk_density_kg_per_m3). The column's mass per height is not
// rho_bulk A (A = pi r^2) along it: a column packed under gravity in a tube is looser in its top
// few tube diameters than below, where the wall carries the weight (Janssen; C1's 80 mm column
// reads 0.60-0.62 solid in its top 250 mm against 0.645 below), denser in its lowest layers, and
// near-monosized elements in a tube a few diameters wide form layers. A column carried at the
// plug speed Q/A, releasing what crosses the plane, delivers that profile, mass(zeta <= V/A)
// (1.065 rho V at a tenth of C1's pour, 1.034 after half). So:
// - elements in rising height zeta, m_k their masses: element k is due once
//     rho_bulk V(t) - M_fibres(t) >= mu_k = m_0 + ... + m_(k-1) + m_k / 2,
//   M_fibres(t) the mass of the fibres released by then, so the mass released follows
//   rho_bulk V(t) to within half an element at every pour check;
// - the column advances d(t) = S^-1(rho_bulk V(t) - M_fibres(t)), S(zeta) the elements' mass
//   below zeta averaged over a window of one tube diameter (the length over which the wall's
//   support varies), and moves at u = rho_bulk Q / S_tot'(d) (S_tot with the fibres), so that
//   it moves faster where it is looser, smoothly: a column whose advance followed the body-by-
//   body mass profile would change speed by tens of percent from one body to the next, and the
//   bodies released before would be caught up (on tests/apps/feed_test.cc's scene an element
//   waited 15 ms behind a fibre so, and the stream delivered 0.58 rho V at a tenth);
// - a fibre is due once its highest member is below the advance, zeta_top <= d(t): the elements
//   its wire rests on have left before it, and those above it leave after it, as it falls away
//   from them; a fibre that waits (below) holds no element back, and the elements make up its
//   mass (M_fibres).
// A body enters the cast at the pose it has in the column then: (centre(t) + its offset from
// the axis, h + zeta - d(t)), at or within the window's smoothing of the outlet plane, with the
// column's velocity (v_inlet,x, v_inlet,y, -u). The column itself is never in the world: its
// bodies keep their packed relative poses until released, so they cost no contact work. The
// bodies released fall away from it under gravity faster than the column moves, and that is
// also the one way the stream can go wrong: a body released before a neighbour sinks, relative
// to the column, by g t^2 / 2 into the neighbour's place (a fibre released by its centroid sinks
// into the element its upper half rests on), and when the neighbour is released a few
// milliseconds later a wire lies in an element's core, where the steel's hard limit throws the
// element out at metres per second (the line of pour of tests/apps/feed_test.cc ejected elements
// at 20 m/s so). A body due is therefore released only clear of the bodies released before it:
// no wire within an element's core or touching another wire, no element overlapping another's
// paste by more than half its own paste layer (the packing's contacts overlap far less);
// otherwise it, and the bodies of its kind due after it, wait in the column for the next pour
// check, while the body in the way falls clear. A body whose height lags the advance d(t) by a
// fibre length or a largest element diameter (whichever is longer) is released regardless, so
// that a stream piled up to the outlet goes on. A waiting element delays the elements behind
// it, so the schedule is followed behind while it waits; what such a stream does not model is
// bodies passing through the place of a held one (they meet nothing there) and the paste
// bridges between the stream and the outlet's lip.
// Released bodies keep their relative poses of the packing: the stream leaves the outlet at the
// packing's solid fraction, then narrows and thins as it falls.
// The pour stops at the stop mass rho_bulk stop_volume_m3: the bodies kept are the lowest by
// release height whose mass below them and half their own is within it, so what enters is
// stop_volume_m3 of concrete at the packing's bulk density, within half a body, from however
// high in the column that mass reaches.
// Heights zeta count from one largest element diameter above the packing's floor: the layer
// ordered by that floor is looser than the bulk and is not poured.
class TubeFeed {
 public:
  // batch: packed around axis 0 with base_z_m = 0 from `order`. Throws std::invalid_argument
  // when the column holds less than the stop mass rho_bulk stop_volume_m3 (the largest diameter
  // of its top aside).
  TubeFeed(const PackedBatch& batch, const std::vector<uint32_t>& order, const core::ElementSet& set,
           const core::FibreGeometry& fibre, double radius_m, double stop_volume_m3, const std::string& scenario_name);

  // Every element index, those released first in release order (rising zeta), the rest after.
  const std::vector<uint32_t>& release_order() const { return release_order_; }
  size_t elements_to_release() const { return element_zeta_m_.size(); }
  int fibres_to_release() const { return int(fibre_zeta_m_.size()); }
  double area_m2() const { return area_m2_; }
  // Of the packed column between a quarter and three quarters of stop_volume_m3 / A above its
  // poured bottom: the outer spheres' volume fraction, and the bulk density (elements and
  // fibres). rho_bulk of the metering.
  double solid_fraction() const { return solid_fraction_; }
  double bulk_density_kg_per_m3() const { return bulk_density_kg_per_m3_; }
  // The mass the schedule calls for by t_s: rho_bulk V(t).
  double scheduled_mass_kg(double t_s, const InletControl& inlet) const {
    return bulk_density_kg_per_m3_ * inlet.poured_volume_m3(t_s);
  }
  // The column's advance d = S^-1(m_kg) when the elements' share m_kg of the scheduled mass is
  // due (the class comment; beyond the column at rho_bulk A per height).
  double travel_m(double m_kg) const;
  // The column's mass per height S_tot'(d) at the advance d, elements and fibres (rho_bulk A
  // beyond the column).
  double mass_per_height_kg_per_m(double d_m) const;

  // Adds to `world` every body due by t_s (the class comment) and not yet released;
  // elements_released and fibres_released count them. The outlet's centre is
  // kept over the formwork (footprint_m: x, y size), radius_m from the side walls: a line of
  // pour stops at the end of the mould.
  void release(double t_s, const InletControl& inlet, double height_m, const Eigen::Vector2d& footprint_m,
               const core::ElementSet& set, core::World& world, size_t& elements_released, int& fibres_released) const;

 private:
  double radius_m_, area_m2_;
  std::vector<uint32_t> release_order_;
  std::vector<double> element_zeta_m_;  // height above the column's bottom, release order
  std::vector<double> element_due_kg_;  // mu_k, release order
  std::vector<core::Vec3> element_offset_m_;  // x, y from the axis; z = zeta
  std::vector<double> fibre_zeta_m_;  // of the highest member, release order
  std::vector<core::Vec3> fibre_offset_m_;  // the centroid's
  std::vector<core::Quat> fibre_orientation_;
  // The smoothed mass profiles S_i = S(i bin_m_) (elements) and S_tot (elements and fibres),
  // non-decreasing (the class comment).
  double bin_m_ = 0;
  std::vector<double> profile_kg_, total_profile_kg_;
  double solid_fraction_ = 0, bulk_density_kg_per_m3_ = 0;
};

}  // namespace sfrscc::sim
