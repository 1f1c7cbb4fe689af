// The pair-law table: everything the engine knows about a pair class, in one place.
//
// A row per pair class of Table 3 of the reference paper, in two parts (as LAMMPS' granular
// pair style composes a pair from sub-models, and Box2D v3 picks a manifold function from a
// table indexed by the two shape types):
//   - the class: which bodies meet (element, fibre member, wall), the effective masses its
//     springs see for the stable step (BallBall, BallClump, ClumpClump, BallWall, ClumpWall);
//   - the law acting on it: the Table 3 law (BallBallLaw ...) or the benchmark's linear Hooke
//     law (LinearHookeLaw<Class>, B1/B2: the same law for every class, its damping per class).
// Each law answers five questions with the same static interface:
//   reach_m(step,pair)      centre distance (sphere–wall: centre-to-surface distance) beyond which
//                           it gives no force and keeps no state: the pair loop's first test;
//   list_pad_m(config,rc,ro) how far beyond the two outer surfaces it can act: the Verlet list and
//                           the broad phase look that much further (paste films, the bridge span);
//   normal(step,pair,S,dS)  the normal law: force, contact flag, friction coefficient, lever arms;
//   tangential(...)         the tangential law, capped by Coulomb;
//   springs(config)         its stiffest springs, for the stable time step (core/stable_step.h).
//
//   class        Table 3 normal                             tangential         reach beyond surfaces
//   ball–ball    Kelvin + six-zone Fig. 5 law (core gap)    Bingham-Hooke      bridge span V_b^(1/3)
//   ball–clump   Bingham in the paste layer, core hard      Bingham-Hooke      0 (inside the layer)
//   clump–clump  paste film Bingham, then steel hard        Bingham-Hooke      paste film
//   ball–wall    Kelvin on the paste, + k_a on the core     Bingham-Hooke      0
//   clump–wall   paste film Bingham, then steel hard        Bingham-Hooke      paste film
//   (benchmark)  max(k_n delta - c_n dS/dt, 0)              spring + Coulomb   0
//
// visit_pair_law below is the one switch over pair classes: the pair loop calls it once per
// pair and runs the law's inline code (no virtual call, no function pointer); the stable step
// and the Verlet list call it per class.
//
// "ball" = two-phase concrete element, "clump" = a steel fibre member sphere. A positive normal
// force is repulsive; S is the gap of the law's surfaces, dS/dt its rate (> 0: separating).
#pragma once

#include <cmath>

#include "core/contact_laws.h"
#include "core/params.h"
#include "core/types.h"
#include "core/world_config.h"

namespace sfrscc::core {

// The masses the stable step compares the springs with (core/stable_step.h): the lightest
// moving element and the fibre's smallest effective mass at a member sphere; +inf: no such body.
struct BodyMasses {
  double element_kg;
  double fibre_kg;
};

// The springs of a law that bound the explicit time step (N/m, N s/m); 0: none.
struct CriticalSprings {
  double k_n_N_per_m, c_n_N_s_per_m, k_t_N_per_m;
};

// What a normal law gives for one pair and step: the force (repulsive > 0); whether the pair is
// in contact (it then has a tangential force and keeps its history); the friction coefficient
// of the Coulomb cap; the lever arms from the two centres to the contact point along the normal.
struct NormalContact {
  double f_n_N = 0;
  double lever_a_m = 0, lever_b_m = 0;
  double mu = 0;
  bool touching = false;
};

// The per-step constants of every law (the divisions of the return mappings once per step and
// class, not once per contact).
struct LawStep {
  const SfrsccContactParams& sp;
  const LinearHookeParams& hk;
  double dt_s;
  BinghamStep normal_bc, normal_cc, normal_cw;
  BinghamHookeStep tangential[kPairClassCount];
  LawStep(const WorldConfig& c, double dt)
      : sp(c.sfrscc),
        hk(c.hooke),
        dt_s(dt),
        normal_bc(sp.ball_clump, dt),
        normal_cc(sp.clump_clump, dt),
        normal_cw(sp.clump_wall, dt),
        tangential{{sp.tangential_ball_ball, dt, sp.cohesive_shear_cap},
                   {sp.tangential_ball_clump, dt, sp.cohesive_shear_cap},
                   {sp.tangential_clump_clump, dt, sp.cohesive_shear_cap},
                   {sp.tangential_ball_wall, dt, sp.cohesive_shear_cap},
                   {sp.tangential_clump_wall, dt, sp.cohesive_shear_cap}} {}
};

// The laws read a pair through an accessor `Pair` with the outer radii ra_m, rb_m (a fibre
// member: the wire radius; a wall: 0) and, on demand, core_a_m(), core_b_m() (the elements'
// aggregate cores), six_zone() (the pair's resolved Fig. 5 law, ball–ball only) and
// fibre_share(slot) (the member contact's share of its fibre's stiff springs, below).
//
// The shared stiff springs. A fibre lying along a surface touches it with up to all its
// members at once, and its body then sees n member springs and dashpots in parallel: the
// explicit step needs n k dt^2/m < 4 and n c dt/m < 2, which 131 members at the shipped step
// break (a fibre pressed flat on the formwork oscillates at 0.05-0.3 m/s instead of coming to
// rest). The hard limit behind the paste (a penalty that keeps the steel out of cores, steel
// and formwork) and the paste film's numerical spring k_num (what lets the film's rigid
// slider be stepped explicitly) are not material constants: each fibre carries one k_hard and
// one c_hard per class, and for clump-clump and clump-wall one k_num, shared equally by its
// member contacts near that limit. A member contact's spring and hard force are
//   k = k_num s,   F_hard = (k_hard delta - c_hard dS/dt) s,   s = 1 / max(1, n_a, n_b),
// n the contacts of the pair's fibre(s) near a hard limit of the class at the previous step
// (kHardSlot; near: the film squeezed for clump-clump and clump-wall, within a wire radius of
// the core for ball-clump); the paste's dashpot C_n is not shared (it is implicit in the
// return mapping, and the film's viscous resistance grows with its area).
// Why that bounds the step: with contact stiffnesses k_c along rows g_c (the contact's normal
// gap rate in the bodies' velocities x), x^T K x = sum_c k_c (g_c x)^2, and with
// (u - v)^2 <= 2u^2 + 2v^2 and (g_c,b x_b)^2 <= x_b^T M_b x_b / m_c,b (Cauchy-Schwarz, m_c,b
// the effective mass of body b at c, at least the fibre's smallest, m_min),
//   omega_max^2 <= max_b sum_{c at b} w_c k_c / m_c,b,   w_c = 2 between two bodies, 1 at a wall.
// Shared, a fibre's contacts of one class sum to at most k_num + k_hard and c_hard, so each
// class adds at most the omega^2 of its single-contact oscillator in core/stable_step.h
// (k_num + k_hard, c_hard against m_min/2 for clump-clump, m_min at a wall): at
// dt_safety 0.3, omega dt <= 0.6 per class, clump-clump and clump-wall together below
// sqrt(2) 0.6 = 0.85 < 2 (the rest of the margin is ball-clump's, below). Unshared, the
// films do not: two parallel wires on the formwork (each upper member in the films of three
// lower ones, 391 clump-clump films over 131 on the formwork) have omega dt = 2.7 with the
// films elastic, 2.4 flowing (the return mapping's spring at the step's Nyquist frequency,
// 2 a k/(1 + a), a = (C_n/dt)/(k + C_n/dt)) at 3.29e-5 s, and never come to rest
// (tests/core/multi_member_test.cc). Ball-clump shares only the hard limit: its Bingham
// element acts in the element's whole paste layer, beyond the members the count reaches, so
// its film springs (n k_num for n members in elements' layers) are outside this bound.
// The count lags a step; a member reaches its hard limit from "near" (the film, 0.25 mm) in
// more than one step unless it moves faster than film/dt (7 m/s at 3.4e-5 s). The counts are
// integers summed with atomic adds (any order, any thread count: the same sums) and are
// recomputed from the stored near_hard flags on a restart.
constexpr int kHardSlots = 3;  // per fibre: ball-clump, clump-clump, clump-wall

// ---------------------------------------------------------------------------------------------
// The pair classes: which bodies meet, and the effective masses of the stable step.

inline double series_mass_kg(double a_kg, double b_kg) { return 1.0 / (1.0 / a_kg + 1.0 / b_kg); }
// Tangential springs act at the surface of a rolling sphere: effective mass 2m/7.
inline double rolling_mass_kg(double m_kg) { return 2.0 * m_kg / 7.0; }

struct BallBall {
  static constexpr PairClass kClass = PairClass::kBallBall;
  static constexpr bool kMemberA = false, kMemberB = false, kWall = false;
  static double normal_mass_kg(const BodyMasses& m) { return m.element_kg / 2; }
  static double tangential_mass_kg(const BodyMasses& m) { return rolling_mass_kg(m.element_kg) / 2; }
};
struct BallClump {
  static constexpr PairClass kClass = PairClass::kBallClump;
  static constexpr bool kMemberA = false, kMemberB = true, kWall = false;
  static double normal_mass_kg(const BodyMasses& m) { return series_mass_kg(m.element_kg, m.fibre_kg); }
  static double tangential_mass_kg(const BodyMasses& m) {
    return series_mass_kg(rolling_mass_kg(m.element_kg), m.fibre_kg);
  }
};
struct ClumpClump {
  static constexpr PairClass kClass = PairClass::kClumpClump;
  static constexpr bool kMemberA = true, kMemberB = true, kWall = false;
  static double normal_mass_kg(const BodyMasses& m) { return m.fibre_kg / 2; }
  static double tangential_mass_kg(const BodyMasses& m) { return m.fibre_kg / 2; }
};
struct BallWall {
  static constexpr PairClass kClass = PairClass::kBallWall;
  static constexpr bool kMemberA = false, kMemberB = false, kWall = true;
  static double normal_mass_kg(const BodyMasses& m) { return m.element_kg; }
  static double tangential_mass_kg(const BodyMasses& m) { return rolling_mass_kg(m.element_kg); }
};
struct ClumpWall {
  static constexpr PairClass kClass = PairClass::kClumpWall;
  static constexpr bool kMemberA = true, kMemberB = false, kWall = true;
  static double normal_mass_kg(const BodyMasses& m) { return m.fibre_kg; }
  static double tangential_mass_kg(const BodyMasses& m) { return m.fibre_kg; }
};

// ---------------------------------------------------------------------------------------------
// Table 3: the SFRSCC laws.

// Every pair of Table 3 shears through the Bingham-Hooke element of its class, capped by the
// Coulomb criterion with the friction coefficient its normal law chose.
template <class Row>
struct BinghamHookeShear : Row {
  static Vec3 tangential(const LawStep& s, const Vec3& n, const Vec3& v_t, const NormalContact& c, Vec3& shear) {
    return bingham_hooke_force_N(s.tangential[int(Row::kClass)], n, v_t, c.f_n_N, c.mu, shear);
  }
};

// Ball–ball: the Fig. 5 law on the gap S of the aggregate cores (Kelvin in the paste layers, the
// aggregate stiffness once the cores touch, then the paste bridge), Bingham-Hooke tangential;
// friction mu_inner once the cores touch, mu_outer on the paste.
struct BallBallLaw : BinghamHookeShear<BallBall> {
  static constexpr bool kResolvedPerPair = true;  // SixZoneLaw::resolve at each Verlet rebuild
  static constexpr int kHardSlot = -1;            // no shared hard limit
  template <class Pair>
  static double reach_m(const LawStep&, const Pair& p) {
    return p.core_a_m() + p.core_b_m() + p.six_zone().s_rup_m;
  }
  // A bridge reaches S_rup = paste_sum + span, span = (f_V (V_shell,i + V_shell,j))^(1/3): for two
  // elements like (rc, ro), 2 V_shell.
  static double list_pad_m(const WorldConfig& c, double rc, double ro) {
    const double shell_m3 = 4.0 / 3.0 * kPi * (ro * ro * ro - rc * rc * rc);
    return std::cbrt(c.sfrscc.ball_ball.bridge_volume_fraction * 2 * shell_m3);
  }
  template <class Pair>
  static NormalContact normal(const LawStep& s, const Pair& p, double dist_m, double rate, ContactHistory& h) {
    const SixZoneLaw& law = p.six_zone();
    const double core_gap = dist_m - (p.core_a_m() + p.core_b_m());
    NormalContact c;
    c.touching = core_gap < law.paste_sum_m || (h.bridge && core_gap < law.s_rup_m);
    c.f_n_N = law.force_N(core_gap, rate, h.bridge);
    c.mu = core_gap < 0 ? s.sp.mu_inner : s.sp.mu_outer;
    c.lever_a_m = dist_m * p.ra_m / (p.ra_m + p.rb_m);
    c.lever_b_m = dist_m - c.lever_a_m;
    return c;
  }
  static CriticalSprings springs(const WorldConfig& c) {
    const auto& p = c.sfrscc;
    return {p.ball_ball.kelvin.k_n_N_per_m + p.ball_ball.k_aggregate_N_per_m, p.ball_ball.kelvin.c_n_N_s_per_m,
            p.tangential_ball_ball.k_s_N_per_m};
  }
};

// Ball–clump: a Bingham element in the element's paste layer (stress-free at first touch), the
// aggregate core behind it as a hard limit (k_hard, c_hard, shared by the fibre's members there).
struct BallClumpLaw : BinghamHookeShear<BallClump> {
  static constexpr bool kResolvedPerPair = false;
  static constexpr int kHardSlot = 0;
  template <class Pair>
  static double reach_m(const LawStep&, const Pair& p) {
    return p.ra_m + p.rb_m;
  }
  static double list_pad_m(const WorldConfig&, double, double) { return 0.0; }
  template <class Pair>
  static NormalContact normal(const LawStep& s, const Pair& p, double dist_m, double rate, ContactHistory& h) {
    // Gap to the element's paste surface; the aggregate core is a hard limit.
    const double overlap = p.ra_m + p.rb_m - dist_m;
    const double core_overlap = p.core_a_m() + p.rb_m - dist_m;
    NormalContact c;
    c.touching = overlap > 0;
    if (c.touching) {
      start_bingham_contact(h, overlap, rate, s.dt_s);
      c.f_n_N = bingham_normal_force_N(s.normal_bc, overlap, h.normal_plastic_m);
      h.near_hard = core_overlap > -p.rb_m;
      if (core_overlap > 0)
        c.f_n_N += p.fibre_share(kHardSlot) *
                   (s.sp.ball_clump.k_hard_N_per_m * core_overlap - s.sp.ball_clump.c_hard_N_s_per_m * rate);
    }
    c.mu = core_overlap > 0 ? s.sp.mu_inner : s.sp.mu_outer;
    c.lever_a_m = dist_m - p.rb_m;
    c.lever_b_m = p.rb_m;
    return c;
  }
  // The series spring k_num bounds the Bingham element's stiffness (the slider || dashpot unit
  // in series only softens it, and its dashpot is implicit), and the hard limit adds k_hard and
  // the explicit c_hard.
  static CriticalSprings springs(const WorldConfig& c) {
    const auto& p = c.sfrscc;
    return {p.ball_clump.k_num_N_per_m + p.ball_clump.k_hard_N_per_m, p.ball_clump.c_hard_N_s_per_m,
            p.tangential_ball_clump.k_s_N_per_m};
  }
};

// Clump–clump: the paste film between the wires (a Bingham element while it is squeezed), then
// steel on steel; friction mu_inner.
struct ClumpClumpLaw : BinghamHookeShear<ClumpClump> {
  static constexpr bool kResolvedPerPair = false;
  static constexpr int kHardSlot = 1;
  template <class Pair>
  static double reach_m(const LawStep& s, const Pair& p) {
    return p.ra_m + p.rb_m + s.sp.clump_clump.paste_film_m;
  }
  static double list_pad_m(const WorldConfig& c, double, double) { return c.sfrscc.clump_clump.paste_film_m; }
  template <class Pair>
  static NormalContact normal(const LawStep& s, const Pair& p, double dist_m, double rate, ContactHistory& h) {
    NormalContact c;
    c.f_n_N = film_then_steel_force_N(s.sp.clump_clump, s.normal_cc, p.ra_m + p.rb_m - dist_m, rate, s.dt_s,
                                      p.fibre_share(kHardSlot), h, c.touching);
    c.mu = s.sp.mu_inner;
    c.lever_a_m = c.lever_b_m = 0.5 * dist_m;
    return c;
  }
  static CriticalSprings springs(const WorldConfig& c) {
    const auto& p = c.sfrscc;
    return {p.clump_clump.k_num_N_per_m + p.clump_clump.k_hard_N_per_m, p.clump_clump.c_hard_N_s_per_m,
            p.tangential_clump_clump.k_s_N_per_m};
  }
};

// Ball–wall: Kelvin on the paste layer, plus the aggregate stiffness once the core reaches the
// formwork; friction as ball–ball.
struct BallWallLaw : BinghamHookeShear<BallWall> {
  static constexpr bool kResolvedPerPair = false;
  static constexpr int kHardSlot = -1;  // no shared hard limit
  template <class Pair>
  static double reach_m(const LawStep&, const Pair& p) {
    return p.ra_m;
  }
  static double list_pad_m(const WorldConfig&, double, double) { return 0.0; }
  template <class Pair>
  static NormalContact normal(const LawStep& s, const Pair& p, double dist_m, double rate, ContactHistory&) {
    const double paste_gap = dist_m - p.ra_m, core_gap = dist_m - p.core_a_m();
    NormalContact c;
    c.touching = paste_gap < 0;
    c.f_n_N = kelvin_wall_force_N(s.sp.ball_wall, s.sp.ball_ball.k_aggregate_N_per_m, paste_gap, core_gap, rate);
    c.mu = core_gap < 0 ? s.sp.mu_inner : s.sp.mu_outer;
    c.lever_a_m = dist_m;
    return c;
  }
  static CriticalSprings springs(const WorldConfig& c) {
    const auto& p = c.sfrscc;
    return {p.ball_wall.k_n_N_per_m + p.ball_ball.k_aggregate_N_per_m, p.ball_wall.c_n_N_s_per_m,
            p.tangential_ball_wall.k_s_N_per_m};
  }
};

// Clump–wall: the paste film on the formwork, then steel on the formwork; friction mu_inner.
struct ClumpWallLaw : BinghamHookeShear<ClumpWall> {
  static constexpr bool kResolvedPerPair = false;
  static constexpr int kHardSlot = 2;
  template <class Pair>
  static double reach_m(const LawStep& s, const Pair& p) {
    return p.ra_m + s.sp.clump_wall.paste_film_m;
  }
  static double list_pad_m(const WorldConfig& c, double, double) { return c.sfrscc.clump_wall.paste_film_m; }
  template <class Pair>
  static NormalContact normal(const LawStep& s, const Pair& p, double dist_m, double rate, ContactHistory& h) {
    NormalContact c;
    c.f_n_N = film_then_steel_force_N(s.sp.clump_wall, s.normal_cw, p.ra_m - dist_m, rate, s.dt_s,
                                      p.fibre_share(kHardSlot), h, c.touching);
    c.mu = s.sp.mu_inner;
    c.lever_a_m = dist_m;
    return c;
  }
  static CriticalSprings springs(const WorldConfig& c) {
    const auto& p = c.sfrscc;
    return {p.clump_wall.k_num_N_per_m + p.clump_wall.k_hard_N_per_m, p.clump_wall.c_hard_N_s_per_m,
            p.tangential_clump_wall.k_s_N_per_m};
  }
};

// ---------------------------------------------------------------------------------------------
// The benchmark law (B1/B2) on any class: overlap of the spheres (or sphere and plane), the
// class's own normal damping c_n[class], one tangential spring and mu for all.
template <class Class>
struct LinearHookeLaw : Class {
  using Class::kClass;
  static constexpr bool kResolvedPerPair = false;
  static constexpr int kHardSlot = -1;  // no shared hard limit
  template <class Pair>
  static double reach_m(const LawStep&, const Pair& p) {
    return p.ra_m + p.rb_m;
  }
  static double list_pad_m(const WorldConfig&, double, double) { return 0.0; }
  template <class Pair>
  static NormalContact normal(const LawStep& s, const Pair& p, double dist_m, double rate, ContactHistory&) {
    const double overlap = p.ra_m + p.rb_m - dist_m;
    NormalContact c;
    c.mu = s.hk.mu;
    c.touching = overlap > 0;
    if (c.touching) {
      c.f_n_N = linear_hooke_normal_N(s.hk.k_n_N_per_m, s.hk.c_n_N_s_per_m[int(kClass)], overlap, rate);
      c.lever_a_m = p.ra_m - 0.5 * overlap;
      c.lever_b_m = p.rb_m - 0.5 * overlap;
    }
    return c;
  }
  static Vec3 tangential(const LawStep& s, const Vec3& n, const Vec3& v_t, const NormalContact& c, Vec3& shear) {
    return linear_hooke_tangential_N(s.hk.k_t_N_per_m, c.mu, n, v_t, s.dt_s, c.f_n_N, shear);
  }
  // The tangential spring k_t bounds the step on the pairs of like bodies (half the body mass);
  // against a wall, or between an element and a fibre, it sees a larger effective mass.
  static CriticalSprings springs(const WorldConfig& c) {
    const bool like_pair = kClass == PairClass::kBallBall || kClass == PairClass::kClumpClump;
    return {c.hooke.k_n_N_per_m, c.hooke.c_n_N_s_per_m[int(kClass)], like_pair ? c.hooke.k_t_N_per_m : 0.0};
  }
};

// ---------------------------------------------------------------------------------------------
// The table: visit(law) with the law of class c under the model; its result is returned.
template <class Visit>
inline decltype(auto) visit_pair_law(ContactModel model, PairClass c, Visit&& visit) {
  const bool hooke = model == ContactModel::kLinearHooke;
  switch (c) {
    case PairClass::kBallBall: return hooke ? visit(LinearHookeLaw<BallBall>{}) : visit(BallBallLaw{});
    case PairClass::kBallClump: return hooke ? visit(LinearHookeLaw<BallClump>{}) : visit(BallClumpLaw{});
    case PairClass::kClumpClump: return hooke ? visit(LinearHookeLaw<ClumpClump>{}) : visit(ClumpClumpLaw{});
    case PairClass::kBallWall: return hooke ? visit(LinearHookeLaw<BallWall>{}) : visit(BallWallLaw{});
    default: return hooke ? visit(LinearHookeLaw<ClumpWall>{}) : visit(ClumpWallLaw{});
  }
}

// How far beyond the outer surfaces a pair of class c can interact under the configured model
// (the Verlet list and the broad phase add it): ball–ball for two elements like (rc, ro).
inline double list_pad_m(const WorldConfig& config, PairClass c, double core_radius_m = 0, double outer_radius_m = 0) {
  return visit_pair_law(config.model, c,
                        [&](auto law) { return decltype(law)::list_pad_m(config, core_radius_m, outer_radius_m); });
}

// True when the class's law is resolved once per pair at each Verlet rebuild (SixZoneLaw).
inline bool resolved_per_pair(ContactModel model, PairClass c) {
  return visit_pair_law(model, c, [](auto law) { return decltype(law)::kResolvedPerPair; });
}

}  // namespace sfrscc::core
