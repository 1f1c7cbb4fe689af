// Scenario files: one YAML file describes a cast. Plain data, SI units inside (m, kg, s, N,
// rad, m³/s). The file uses mm, L, L/s, degrees and kg/m³ where users think in them, always
// with the unit in the key name (`paste_layer_mm`), converted once here at load.
//
// Each parameter is declared once, beside its struct: its default is the member initializer,
// and the struct's declare_params() gives its key, file unit, allowed range and one line of
// doc. The contact laws are the engine's own structs, declared in core/params.h (plain data,
// no engine code), so the scenario holds them as they are. scenario.cc walks the declarations
// with one visitor each for reading, writing, equality and the reference (docs/scenario.md);
// the checks that relate several keys are written out there. A new key: a member with its
// default and one declare_params line; nothing else.
//
// The apps layer converts the physical inputs (paste yield stress, plastic viscosity, contact
// time and restitution) into raw law parameters; this file only parses and range-checks them.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/params.h"
#include "io/scenario_budget.h"

namespace sfrscc::io {

// One value of an enumerated key: its word in the file and one line of doc.
template <class E>
struct Choice {
  const char* name;
  E value;
  const char* doc;
};

// What an optional number's absence is written as: "auto" (the program computes it) or null.
enum class Absent { kAuto, kNull };
// An optional section either may be written as null (and is written so when absent), or is left
// out of the file when absent.
enum class Presence { kNullable, kOmitted };
// Lists of sections in block style (one mapping per line group) or flow style ([{...}, ...]).
enum class ListStyle { kBlock, kFlow };

using core::Param;
using core::ParamSection;
using core::ParamUnit;
using core::closed_range;
using core::above_range;
using core::open_range;
using core::below_range;

inline constexpr double kRadiansPerDegree = 3.14159265358979323846 / 180.0;

// Every scenario problem (missing file, YAML syntax, unknown key, wrong type, value out of
// range, missing required key) is reported as ONE line:
//   FILE:LINE: key 'section.key' = VALUE: allowed RANGE/TYPE
// so that a user (or an editor's error parser) can jump straight to the offending line.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The components of Table 1 of the reference paper (content in kg/m³).
enum class MixComponent {
  kCement,
  kSand0To5,
  kSand5To10,
  kGravel10To20,
  kWater,
  kSuperplasticizer,
  kActivator,
  kFibres,
};
// The name used in scenario files ("sand_5_10", ...), without the "_kg_per_m3" unit suffix.
std::string mix_component_name(MixComponent component);

// Table 1 of the reference paper, kg/m³; the defaults are mix C1. Only the hydration activator
// (5.85 / 6.75 / 7.95) and the fibres (60 / 90 / 120) differ between C1, C2 and C3, so those
// two keys are required in every file; the others default to Table 1.
struct MixSection {
  double cement_kg_per_m3 = 425.0;         // CEM II 42.5R
  double sand_0_5_kg_per_m3 = 1325.0;      // granite, part of the mortar (docs/model.md §1)
  double sand_5_10_kg_per_m3 = 150.0;      // granite, element cores
  double gravel_10_20_kg_per_m3 = 250.0;   // granite, element cores
  double water_kg_per_m3 = 200.0;
  double superplasticizer_kg_per_m3 = 4.5;  // Pozzoloth 7003
  double activator_kg_per_m3 = 5.85;       // Master paste 3850: C1 5.85, C2 6.75, C3 7.95
  double fibres_kg_per_m3 = 60.0;          // steel fibres: C1 60, C2 90, C3 120

  double component_kg_per_m3(MixComponent component) const;
  // Sum of all components: ≈ 2,420 kg/m³ for the mixes of Table 1.
  double total_kg_per_m3() const;
};
template <class V>
void declare_params(V& v, const MixSection*) {
  using S = MixSection;
  constexpr core::ParamRange kContent = closed_range(0.0, 5000.0);
  const ParamUnit u = ParamUnit::kKgPerM3;
  v.number(&S::cement_kg_per_m3, {"cement_kg_per_m3", u, kContent, "CEM II 42.5R"});
  v.number(&S::sand_0_5_kg_per_m3, {"sand_0_5_kg_per_m3", u, kContent, "granite 0-5 mm: part of the mortar (paste layer)"});
  v.number(&S::sand_5_10_kg_per_m3, {"sand_5_10_kg_per_m3", u, kContent, "granite 5-10 mm: element cores"});
  v.number(&S::gravel_10_20_kg_per_m3, {"gravel_10_20_kg_per_m3", u, kContent, "granite 10-20 mm: element cores"});
  v.number(&S::water_kg_per_m3, {"water_kg_per_m3", u, kContent, "water"});
  v.number(&S::superplasticizer_kg_per_m3, {"superplasticizer_kg_per_m3", u, kContent, "Pozzoloth 7003"});
  v.number(&S::activator_kg_per_m3, {"activator_kg_per_m3", u, kContent,
                                     "Master paste 3850: C1 5.85, C2 6.75, C3 7.95", true});
  v.number(&S::fibres_kg_per_m3, {"fibres_kg_per_m3", u, kContent,
                                  "steel fibre dosage: C1 60, C2 90, C3 120 (count: fibre.count_convention)", true});
}

// How element core diameters are drawn inside one fraction's [d_min, d_max].
enum class SizeDistribution {
  kMassUniform,    // equal mass per diameter interval (a straight line on a grading curve)
  kNumberUniform,  // equal number of cores per diameter interval
};
inline constexpr Choice<SizeDistribution> kSizeDistributions[] = {
    {"mass_uniform", SizeDistribution::kMassUniform, "equal mass per diameter interval"},
    {"number_uniform", SizeDistribution::kNumberUniform, "equal number of cores per diameter interval"}};
// The Table 1 entries element cores may draw their mass from.
inline constexpr Choice<MixComponent> kCoreComponents[] = {
    {"sand_0_5", MixComponent::kSand0To5, "mix.sand_0_5_kg_per_m3"},
    {"sand_5_10", MixComponent::kSand5To10, "mix.sand_5_10_kg_per_m3"},
    {"gravel_10_20", MixComponent::kGravel10To20, "mix.gravel_10_20_kg_per_m3"}};

// One fraction of element cores (docs/model.md §1: cores follow the coarse gradation of the mix,
// gravel 10–20 mm and sand 5–10 mm; the 0–5 mm sand belongs to the mortar).
struct GradationFraction {
  std::string name;
  double d_min_m = 0.0;
  double d_max_m = 0.0;
  MixComponent mix_component = MixComponent::kGravel10To20;  // which Table 1 entry gives its mass
  double density_kg_per_m3 = 2650.0;                         // granite
  SizeDistribution distribution = SizeDistribution::kMassUniform;
};
template <class V>
void declare_params(V& v, const GradationFraction*) {
  using S = GradationFraction;
  v.text(&S::name, {"name", ParamUnit::kNone, {}, "names the fraction; unique", true});
  v.number(&S::d_min_m, {"d_min_mm", ParamUnit::kMillimetre, above_range(0.0, 200.0),
                         "smallest core diameter; below d_max_mm", true});
  v.number(&S::d_max_m, {"d_max_mm", ParamUnit::kMillimetre, above_range(0.0, 200.0), "largest core diameter", true});
  v.choice(&S::mix_component, {"mix_component", ParamUnit::kNone, {},
                               "the Table 1 entry giving its mass; each at most once", true},
           kCoreComponents);
  v.number(&S::density_kg_per_m3, {"density_kg_per_m3", ParamUnit::kKgPerM3, above_range(0.0, 20000.0),
                                   "aggregate density (granite)"});
  v.choice(&S::distribution, {"distribution", ParamUnit::kNone, {}, "how diameters are drawn in [d_min, d_max]"},
           kSizeDistributions);
}

struct GradationSection {
  std::vector<GradationFraction> fractions = default_fractions();
  // δ_p, the paste (mortar) layer around every core: outer radius R = r_c + δ_p. Filling the
  // mould needs δ_p ≈ 2.7–3.1 mm (docs/model.md §1).
  double paste_layer_m = 3.0 / 1000.0;
  // Scale the element density so that the total mass equals the mix's (the shells hold ≈45 %
  // of the volume against ≈85 % mortar in reality, docs/model.md §1).
  bool scale_density_to_mix = true;

  static std::vector<GradationFraction> default_fractions();
};
template <class V>
void declare_params(V& v, const GradationSection*) {
  using S = GradationSection;
  v.section_list(&S::fractions, {"fractions", "core fractions (at least one); replaces the default list"}, 1,
                 ListStyle::kBlock);
  v.number(&S::paste_layer_m, {"paste_layer_mm", ParamUnit::kMillimetre, above_range(0.0, 50.0),
                               "delta_p, the paste layer around every core (filling the cube needs about 2.7-3.1)"});
  v.flag(&S::scale_density_to_mix, {"scale_density_to_mix", ParamUnit::kNone, {},
                                    "scale the element density so that the mass equals the mix's"});
}

enum class FibreShape { kHooked4d, kStraight };
inline constexpr Choice<FibreShape> kFibreShapes[] = {
    {"hooked_4d", FibreShape::kHooked4d, "Dramix-type 4D: three bends per end (fibre.hook)"},
    {"straight", FibreShape::kStraight, "a straight wire"}};

// Which wire length turns the dosage (kg/m³) into a fibre count (docs/model.md §1): the 60 mm
// straight wire (0.208 g: 973 / 1,460 / 1,946 fibres at 60 / 90 / 120 kg/m³ in the 150 mm
// cube) or the developed length of the hooked fibre (942 / 1,413 / 1,884).
enum class FibreCountConvention { kStraightWire, kDevelopedLength };
inline constexpr Choice<FibreCountConvention> kFibreCountConventions[] = {
    {"straight_wire", FibreCountConvention::kStraightWire, "the mass of a straight wire of length_mm"},
    {"developed_length", FibreCountConvention::kDevelopedLength, "the mass of the hooked centreline"}};

// Hook of the Dramix-type 4D fibre; not given in the paper, so a parameter (docs/model.md §1:
// three bends per end, ±40°, segments 2.2 / 2.0 / 1.8 mm from the shaft outwards).
struct HookSection {
  double bend_angle_rad = 40.0 * kRadiansPerDegree;
  std::vector<double> segments_m = {2.2 / 1000.0, 2.0 / 1000.0, 1.8 / 1000.0};
};
template <class V>
void declare_params(V& v, const HookSection*) {
  using S = HookSection;
  v.number(&S::bend_angle_rad, {"bend_angle_deg", ParamUnit::kDegree, open_range(0.0, 90.0), "angle of each bend"});
  v.numbers(&S::segments_m, {"segments_mm", ParamUnit::kMillimetre, above_range(0.0, 100.0),
                             "segment lengths from the shaft outwards; both hooks fit: 2 x sum < length_mm"},
            1, 8);
}

// The fibre ("clump", Table 2 of the paper): 60 mm tip to tip, Ø 0.75 mm, 131 spheres.
struct FibreSection {
  FibreShape shape = FibreShape::kHooked4d;
  double length_m = 60.0 / 1000.0;      // tip to tip
  double diameter_m = 0.75 / 1000.0;
  int spheres = 131;                    // contact spheres at equal arc length
  double steel_density_kg_per_m3 = 7850.0;
  HookSection hook{};                   // used by shape kHooked4d only
  FibreCountConvention count_convention = FibreCountConvention::kStraightWire;
  // Explicit number of fibres; empty: from the dosage (mix.fibres_kg_per_m3) and the
  // count convention.
  std::optional<int64_t> count;
};
template <class V>
void declare_params(V& v, const FibreSection*) {
  using S = FibreSection;
  v.choice(&S::shape, {"shape", ParamUnit::kNone, {}, "the fibre's form"}, kFibreShapes);
  v.number(&S::length_m, {"length_mm", ParamUnit::kMillimetre, above_range(0.0, 1000.0), "tip to tip"});
  v.number(&S::diameter_m, {"diameter_mm", ParamUnit::kMillimetre, above_range(0.0, 10.0), "wire diameter"});
  v.integer(&S::spheres, {"spheres", ParamUnit::kNone, closed_range(2, 100000), "contact spheres at equal arc length"});
  v.number(&S::steel_density_kg_per_m3, {"steel_density_kg_per_m3", ParamUnit::kKgPerM3, above_range(0.0, 20000.0),
                                         "steel density"});
  v.section(&S::hook, {"hook", "the hooks of shape hooked_4d"});
  v.choice(&S::count_convention, {"count_convention", ParamUnit::kNone, {}, "which wire mass turns the dosage into a count"},
           kFibreCountConventions);
  v.optional_integer(&S::count, {"count", ParamUnit::kNone, closed_range(0, 100000000),
                                 "explicit number of fibres; auto: from mix.fibres_kg_per_m3"});
}

// ---- contact: the engine's own parameter structs (core/params.h, declared there) ----

// The contact section of a scenario: the SFRSCC laws of Table 3 (the members of
// core::SfrsccContactParams, with its defaults and declarations), and what only a scenario
// says: which law set the engine uses, the paste's physical inputs, the benchmark law, and the
// Kelvin laws given as a contact time and restitution. The apps layer turns those inputs into
// raw law parameters once the elements are known (their mean mass, diameter, solid fraction).
struct ContactSection : core::SfrsccContactParams {
  core::ContactModel model = core::ContactModel::kSfrscc;
  // Physical inputs of the paste (docs/model.md §2, Love–Weber estimates); both given or neither.
  // When given, the apps layer derives the bonds and dashpots from them.
  std::optional<double> paste_yield_stress_Pa;   // τ0
  std::optional<double> plastic_viscosity_Pa_s;  // μ_p
  // The concrete's yield stress and plastic viscosity as a concrete rheometer reads them (not the
  // paste's): mapped to the element shear laws, the bridge's τ0, the element-element C_n (in place
  // of ball_ball.kelvin's) and the Coulomb cap through the calibration table of
  // sim/concrete_rheology_map.h (docs/rheology.md). Both given or neither,
  // and not with the paste's inputs. Without them the tangential laws are the expert's raw values.
  std::optional<double> concrete_yield_stress_Pa;
  std::optional<double> concrete_plastic_viscosity_Pa_s;
  core::LinearHookeParams linear_hooke{};
  // ball_ball.kelvin and ball_wall given as contact time and restitution (empty: k_n/C_n).
  std::optional<core::KelvinTiming> ball_ball_kelvin_timing;
  std::optional<core::KelvinTiming> ball_wall_timing;

  bool physical_rheology() const { return paste_yield_stress_Pa.has_value(); }
  // Where the contact-time form of one of this section's Kelvin laws is kept; nullptr for a
  // law that takes k_n/C_n only.
  const std::optional<core::KelvinTiming>* timing_of(const core::KelvinParams& law) const;
  std::optional<core::KelvinTiming>* timing_of(const core::KelvinParams& law);
};
inline constexpr Choice<core::ContactModel> kContactModels[] = {
    {"sfrscc", core::ContactModel::kSfrscc, "the laws of Table 3"},
    {"linear_hooke", core::ContactModel::kLinearHooke, "the benchmark law of B1/B2 (linear_hooke below)"}};
template <class V>
void declare_params(V& v, const ContactSection*) {
  using S = ContactSection;
  v.choice(&S::model, {"model", core::ParamUnit::kNone, {}, "which law set the engine uses"}, kContactModels);
  v.optional_number(&S::paste_yield_stress_Pa,
                    {"paste_yield_stress_Pa", core::ParamUnit::kPascal, core::above_range(0.0, 1.0e6),
                     "tau0 of the paste: sets the bridge's tau0 and the element shear laws (Love-Weber)"},
                    Absent::kNull);
  v.optional_number(&S::plastic_viscosity_Pa_s,
                    {"plastic_viscosity_Pa_s", core::ParamUnit::kPascalSecond, core::above_range(0.0, 1.0e6),
                     "mu_p of the paste, with paste_yield_stress_Pa (Love-Weber)"},
                    Absent::kNull);
  v.optional_number(&S::concrete_yield_stress_Pa,
                    {"concrete_yield_stress_Pa", core::ParamUnit::kPascal, core::above_range(0.0, 1.0e6),
                     "the concrete's yield stress (rheometer reading), through the calibration table (docs/rheology.md)"},
                    Absent::kNull);
  v.optional_number(&S::concrete_plastic_viscosity_Pa_s,
                    {"concrete_plastic_viscosity_Pa_s", core::ParamUnit::kPascalSecond, core::above_range(0.0, 1.0e6),
                     "the concrete's plastic viscosity, with concrete_yield_stress_Pa (calibration table)"},
                    Absent::kNull);
  core::declare_params(v, static_cast<const core::SfrsccContactParams*>(nullptr));
  v.section(&S::linear_hooke, {"linear_hooke", "model linear_hooke only (benchmark cases B1/B2)"});
}

// The mould's shape. Origin at a bottom corner of its bounding box, x and y along the floor
// edges, z up (pouring face up, paper §3.1).
enum class MouldShape { kBox, kCylinder };
inline constexpr Choice<MouldShape> kMouldShapes[] = {
    {"box", MouldShape::kBox, "floor and four side planes (open top) or six: size_mm is its inner size"},
    {"cylinder", MouldShape::kCylinder,
     "a vertical cylinder inscribed in size_mm (diameter size_mm[0] = size_mm[1], height size_mm[2]): floor and "
     "inner face (open top), or a lid too"}};

// A reinforcement bar: a steel cylinder from start to end (its axis, any direction), with flat
// end caps, inside the mould's bounding box (docs/model.md §1.3).
struct BarSection {
  std::array<double, 3> start_m = {0.0, 0.0, 0.0};
  std::array<double, 3> end_m = {0.0, 0.0, 0.0};
  double diameter_m = 12.0 / 1000.0;
};
template <class V>
void declare_params(V& v, const BarSection*) {
  using S = BarSection;
  const ParamUnit mm = ParamUnit::kMillimetre;
  v.numbers(&S::start_m, {"start_mm", mm, closed_range(-100000.0, 100000.0), "one end of the axis (x, y, z)", true});
  v.numbers(&S::end_m, {"end_mm", mm, closed_range(-100000.0, 100000.0), "the other end; differs from start_mm", true});
  v.number(&S::diameter_m, {"diameter_mm", mm, above_range(0.0, 1000.0), "bar diameter (nominal)"});
}

// A solid box in or around the mould (an insert, a partition, the gate of an L-box): the
// concrete flows around it, under the formwork's laws.
struct BlockSection {
  std::array<double, 3> min_m = {0.0, 0.0, 0.0};
  std::array<double, 3> max_m = {0.0, 0.0, 0.0};
};
template <class V>
void declare_params(V& v, const BlockSection*) {
  using S = BlockSection;
  const ParamUnit mm = ParamUnit::kMillimetre;
  v.numbers(&S::min_m, {"min_mm", mm, closed_range(-100000.0, 100000.0), "lowest corner (x, y, z)", true});
  v.numbers(&S::max_m, {"max_mm", mm, closed_range(-100000.0, 100000.0), "highest corner; above min_mm on every axis",
                        true});
}

// The formwork: the mould (a box or a cylinder) and, inside it, solid blocks and reinforcement
// bars. Every part takes the formwork's laws of Table 3 (contact.ball_wall, contact.clump_wall);
// the bars may have their own Coulomb coefficient.
struct FormworkSection {
  MouldShape shape = MouldShape::kBox;
  std::array<double, 3> size_m = {0.150, 0.150, 0.150};
  bool open_top = true;
  std::vector<BlockSection> blocks;
  std::vector<BarSection> bars;
  // The Coulomb coefficient of every contact with a bar (ribbed steel); empty: the Table 3
  // reading of every formwork (docs/model.md §2.5).
  std::optional<double> bar_friction;
};
template <class V>
void declare_params(V& v, const FormworkSection*) {
  using S = FormworkSection;
  v.choice(&S::shape, {"shape", ParamUnit::kNone, {}, "the mould's shape"}, kMouldShapes);
  v.numbers(&S::size_m, {"size_mm", ParamUnit::kMillimetre, above_range(0.0, 100000.0),
                         "inner size x, y, z (cylinder: diameter, diameter, height)", true});
  v.flag(&S::open_top, {"open_top", ParamUnit::kNone, {}, "true: no lid (the paper's mould); false: a closed mould"});
  v.section_list(&S::blocks, {"blocks", "solid boxes in the mould (inserts, partitions, gates)"}, 0, ListStyle::kFlow);
  v.section_list(&S::bars, {"bars", "reinforcement bars, each within the mould's bounding box"}, 0, ListStyle::kFlow);
  v.optional_number(&S::bar_friction, {"bar_friction", ParamUnit::kNone, core::kFrictionRange,
                                       "Coulomb coefficient of every contact with a bar; auto: the formwork's (Table 3)"},
                    Absent::kAuto);
}

// One change of the pouring rate: from time_s on, the rate is rate_m3_per_s.
struct PourStep {
  double time_s = 0.0;
  double rate_m3_per_s = 0.0;
};
template <class V>
void declare_params(V& v, const PourStep*) {
  using S = PourStep;
  v.number(&S::time_s, {"t_s", ParamUnit::kSecond, above_range(0.0, 1.0e7), "from this time on; increasing", true});
  v.number(&S::rate_m3_per_s, {"rate_l_per_s", ParamUnit::kLitrePerSecond, closed_range(0.0, 1.0e6), "the rate", true});
}

// Concrete enters through a circular inlet above the mould (docs/model.md §1 "Pouring").
// How the concrete enters the mould.
// - kStream: the elements are spawned one by one in a 20 mm band above the inlet disc, each clear
//   of the others' paste, at the flow rate. Such a stream is loose: in the shipped C1 cast it
//   holds about 25 % solid (outer spheres) at the inlet and 10-15 % in flight, against 59 % in the
//   bed, so it compacts 2.5-6 times on landing, and an affine vertical compression of that order
//   lays isotropic fibres flat (|p_z| 0.5 -> ~0.2). Fresh concrete is incompressible: a real
//   stream narrows as it falls, it does not thin out.
// - kPackedBatch: the whole batch is first packed at rest under gravity in a cylinder of the
//   inlet's radius (the bed's own density), the fibres are inserted among the packed elements at
//   random positions and orientations, and the batch is released at rest at t = 0 with its
//   bottom at height_m: a tipped bucket whose contents leave as one dense mass.
//   flow_rate_m3_per_s is not used, and a schedule is refused.
// - kTube: the batch is packed as for kPackedBatch in a tube of the inlet's radius standing on
//   the outlet, and the column is carried down through the outlet at the plug speed Q(t)/A
//   that delivers the inlet's rate at the packing's own density; each body enters the cast
//   where it crosses the outlet plane, at the plug velocity plus the outlet's own
//   (sim/feed.h). One dense, coherent stream at the scheduled rate, fibres isotropic in the
//   whole fed volume; the pour stops once the released concrete, at the packing's bulk
//   density, fills pour_volume_m3 (auto: the formwork) times 1 + fill_excess.
enum class InletFeed { kStream, kPackedBatch, kTube };
inline constexpr Choice<InletFeed> kInletFeeds[] = {
    {"stream", InletFeed::kStream, "elements spawned one by one above the inlet at the flow rate"},
    {"packed_batch", InletFeed::kPackedBatch, "the batch packed at rest in the inlet's cylinder, released at once"},
    {"tube", InletFeed::kTube,
     "the batch packed in a tube on the outlet, discharged through it at the flow rate as one dense stream"}};

struct InletSection {
  InletFeed feed = InletFeed::kStream;
  std::array<double, 2> centre_m = {0.075, 0.075};  // x, y in the formwork frame
  double height_m = 0.300;                          // above the floor (z)
  double radius_m = 0.025;
  double flow_rate_m3_per_s = 1.0e-3;               // from t = 0 until the first schedule step
  std::vector<PourStep> schedule;                   // strictly increasing times
  std::optional<double> pour_volume_m3;             // empty: the formwork volume
  std::array<double, 2> velocity_m_per_s = {0.0, 0.0};  // the outlet's velocity from t = 0 (a line of pour)
  double fill_excess = 0.05;                        // feed tube: poured beyond the volume that fills the mould
};
template <class V>
void declare_params(V& v, const InletSection*) {
  using S = InletSection;
  v.choice(&S::feed, {"feed", ParamUnit::kNone, {}, "how the concrete enters"}, kInletFeeds);
  v.numbers(&S::centre_m, {"centre_mm", ParamUnit::kMillimetre, closed_range(-100000.0, 100000.0),
                           "x, y over the mould, within formwork.size_mm", true});
  v.number(&S::height_m, {"height_mm", ParamUnit::kMillimetre, above_range(0.0, 100000.0),
                          "inlet height above the floor (packed_batch: of the batch's bottom)", true});
  v.number(&S::radius_m, {"radius_mm", ParamUnit::kMillimetre, above_range(0.0, 10000.0),
                          "inlet radius (packed_batch: at most the distance to the nearest side wall)", true});
  v.number(&S::flow_rate_m3_per_s, {"flow_rate_l_per_s", ParamUnit::kLitrePerSecond, above_range(0.0, 1.0e6),
                                    "rate from t = 0 on (feed stream)", true});
  v.optional_number(&S::pour_volume_m3, {"pour_volume_l", ParamUnit::kLitre, above_range(0.0, 1.0e9),
                                         "total poured; auto: the formwork volume"},
                    Absent::kAuto);
  v.section_list(&S::schedule, {"schedule", "changes of the rate, piecewise constant (feed stream or tube)"}, 0,
                 ListStyle::kFlow);
  v.numbers(&S::velocity_m_per_s, {"velocity_mm_per_s", ParamUnit::kMillimetrePerSecond, closed_range(-10000.0, 10000.0),
                                   "x, y velocity of the outlet from t = 0: a line of pour (feed stream or tube)"});
  v.number(&S::fill_excess, {"fill_excess", ParamUnit::kNone, closed_range(0.0, 1.0),
                             "feed tube: stop once the packed volume poured is (1 + this) x pour_volume_l"});
}

struct TimeSection {
  std::optional<double> dt_s;        // empty ("auto"): from the stiffest contact (docs/model.md §3)
  double max_time_s = 10.0;
  double settle_kinetic_energy_J = 1.0e-5;  // below this total kinetic energy the cast is settled
  double settle_hold_s = 0.5;               // ... for this long, after the pour has ended
};
template <class V>
void declare_params(V& v, const TimeSection*) {
  using S = TimeSection;
  v.optional_number(&S::dt_s, {"dt_s", ParamUnit::kSecond, above_range(0.0, 1.0),
                               "time step; auto: the stable limit (a larger one is refused)"},
                    Absent::kAuto);
  v.number(&S::max_time_s, {"max_time_s", ParamUnit::kSecond, above_range(0.0, 1.0e7), "simulated time limit", true});
  v.number(&S::settle_kinetic_energy_J, {"settle_kinetic_energy_J", ParamUnit::kJoule, closed_range(0.0, 1.0e9),
                                         "total kinetic energy below which the cast is at rest ..."});
  v.number(&S::settle_hold_s, {"settle_hold_s", ParamUnit::kSecond, closed_range(0.0, 1.0e7),
                               "... held this long after the pour: settled"});
}

// Orientation numbers measured on the specimen (inductive method, Table 4), drawn as the
// black ellipses of Fig. 7. Only C1 carries values: C2 and C3 are held out (docs/validation.md).
struct ExperimentalEta {
  double eta_x = 0.0;
  double eta_y = 0.0;
  double eta_z = 0.0;
};
template <class V>
void declare_params(V& v, const ExperimentalEta*) {
  using S = ExperimentalEta;
  v.number(&S::eta_x, {"eta_x", ParamUnit::kNone, core::kFractionRange, "measured eta along x", true});
  v.number(&S::eta_y, {"eta_y", ParamUnit::kNone, core::kFractionRange, "measured eta along y", true});
  v.number(&S::eta_z, {"eta_z", ParamUnit::kNone, core::kFractionRange, "measured eta along z", true});
}

struct OutputSection {
  double snapshot_period_s = 0.1;
  bool images = true;
  int image_size_px = 1024;
  std::array<int, 3> grid = {3, 3, 3};  // regions of the orientation field along x, y, z
  std::optional<ExperimentalEta> experimental;
  bool xdmf = true;                     // XDMF sidecar next to the HDF5 cast file (ParaView)
};
template <class V>
void declare_params(V& v, const OutputSection*) {
  using S = OutputSection;
  v.number(&S::snapshot_period_s, {"snapshot_period_s", ParamUnit::kSecond, above_range(0.0, 1.0e7),
                                   "HDF5 snapshot every this much simulated time"});
  v.flag(&S::images, {"images", ParamUnit::kNone, {}, "top.png, side.png (Fig. 7) and fibres.png (Fig. 6)"});
  v.integer(&S::image_size_px, {"image_size_px", ParamUnit::kNone, closed_range(16, kMaxRenderImageSide_px), "image width and height (the renderer's largest)"});
  v.integers(&S::grid, {"grid", ParamUnit::kNone, closed_range(1, 1000), "orientation regions along x, y, z"});
  v.optional_section(&S::experimental,
                     {"experimental", "measured orientation numbers drawn as the black ellipses of Fig. 7 (C1 only)"},
                     Presence::kNullable);
  v.flag(&S::xdmf, {"xdmf", ParamUnit::kNone, {}, "XDMF sidecar next to the HDF5 file (ParaView)"});
}

// The slump-flow test (EN 12350-8, docs/validation.md §2), read by sfrscc_slump
// only; cast scenarios leave it out. The Abrams cone (a frustum, base Ø 200 mm, top Ø 100 mm,
// height 300 mm, Ω = 5.498 L) stands on the base plate (the floor z = 0), is filled with the
// mix's elements, which settle in it, and is lifted vertically by its height in lift_time_s.
struct SlumpFlowSection {
  double cone_base_diameter_m = 200.0 / 1000.0;
  double cone_top_diameter_m = 100.0 / 1000.0;
  double cone_height_m = 300.0 / 1000.0;
  double lift_time_s = 2.0;        // EN 12350-8: 1–3 s
  double fill_settle_s = 1.5;      // at most this long for the filled cone to settle before the lift
  double measure_diameter_m = 500.0 / 1000.0;  // T500: time for the spread to reach this diameter
  // EN 12350-8 reads SF once the flow has stopped: the spread is over when, besides the kinetic
  // energy criterion (time.settle_*), SF grew by less than this rate over the last
  // time.settle_hold_s. A spread creeps long after its kinetic energy is small (the reference
  // grew 21 mm in the 2 s before the energy criterion alone ended it at 9 s). 0: energy only.
  double stop_spread_rate_m_per_s = 1.0 / 1000.0;
};
template <class V>
void declare_params(V& v, const SlumpFlowSection*) {
  using S = SlumpFlowSection;
  const ParamUnit mm = ParamUnit::kMillimetre;
  v.number(&S::cone_base_diameter_m, {"cone_base_diameter_mm", mm, above_range(0.0, 10000.0), "EN 12350-8: 200"});
  v.number(&S::cone_top_diameter_m, {"cone_top_diameter_mm", mm, above_range(0.0, 10000.0), "EN 12350-8: 100"});
  v.number(&S::cone_height_m, {"cone_height_mm", mm, above_range(0.0, 10000.0), "EN 12350-8: 300"});
  v.number(&S::lift_time_s, {"lift_time_s", ParamUnit::kSecond, above_range(0.0, 60.0),
                             "the cone rises by its height in this time (EN: 1-3 s)"});
  v.number(&S::fill_settle_s, {"fill_settle_s", ParamUnit::kSecond, closed_range(0.0, 100.0),
                               "longest settling of the filled cone before the lift"});
  v.number(&S::measure_diameter_m, {"measure_diameter_mm", mm, above_range(0.0, 100000.0),
                                    "T500 is the time for the spread to reach this diameter"});
  v.number(&S::stop_spread_rate_m_per_s, {"stop_spread_rate_mm_per_s", ParamUnit::kMillimetrePerSecond,
                                          closed_range(0.0, 10000.0),
                                          "stopped when SF grew less than this over time.settle_hold_s; 0: energy only"});
}

// The virtual rheometer (sfrscc_rheometer, docs/rheology.md): a shear cell of the mix's
// elements, periodic in x and y, between two rough plates (a layer of fixed elements each) a
// gap apart in z; the bottom plate is still, the top one moves at V = shear rate x gap along x
// and is free in z under the normal stress. Cast scenarios leave it out. Sizes are counted in
// the mean outer diameter D of the mix's elements (11-26 mm for the shipped gradation).
struct RheometerSection {
  std::vector<double> normal_stresses_Pa = {500.0, 2000.0};
  std::vector<double> shear_rates_1_per_s = {20.0, 10.0, 5.0, 2.0, 1.0, 0.5};
  double strain_per_point = 5.0;       // averaged, after the transient
  double transient_strain = 1.0;       // sheared before each point's window
  double cell_width_diameters = 10.0;  // L_x = L_y, in D
  double cell_height_diameters = 10.0;  // gap between the plates' centre planes, in D
  bool fibres = false;                 // the mix's fibres in the cell (dosage mix.fibres_kg_per_m3)
  double sample_strain = 0.02;         // strain between two stress samples
};
template <class V>
void declare_params(V& v, const RheometerSection*) {
  using S = RheometerSection;
  v.numbers(&S::normal_stresses_Pa, {"normal_stresses_Pa", ParamUnit::kPascal, closed_range(100.0, 20000.0),
                                     "normal stresses on the plates, each a flow curve (a cast sees about 300-4000)"},
            1, 8);
  v.numbers(&S::shear_rates_1_per_s, {"shear_rates_1_per_s", ParamUnit::kNone, closed_range(0.01, 1000.0),
                                      "imposed shear rates V/gap, 1/s, distinct; run from the first to the last"},
            3, 32);
  v.number(&S::strain_per_point, {"strain_per_point", ParamUnit::kNone, closed_range(5.0, 10000.0),
                                  "strain units averaged per point, after the transient"});
  v.number(&S::transient_strain, {"transient_strain", ParamUnit::kNone, closed_range(0.0, 1000.0),
                                  "strain units sheared before each point's window (not averaged)"});
  v.number(&S::cell_width_diameters, {"cell_width_diameters", ParamUnit::kNone, closed_range(10.0, 50.0),
                                      "periodic width L_x = L_y in mean outer element diameters"});
  v.number(&S::cell_height_diameters, {"cell_height_diameters", ParamUnit::kNone, closed_range(10.0, 50.0),
                                       "gap between the plates in mean outer element diameters"});
  v.flag(&S::fibres, {"fibres", ParamUnit::kNone, {}, "the mix's fibres in the cell (its dosage)"});
  v.number(&S::sample_strain, {"sample_strain", ParamUnit::kNone, closed_range(1.0e-4, 0.5),
                               "strain between two stress samples"});
}

struct Scenario {
  std::string name;
  uint64_t seed = 1;
  int threads = 0;  // 0: all cores
  MixSection mix{};
  GradationSection gradation{};
  FibreSection fibre{};
  ContactSection contact{};
  FormworkSection formwork{};
  InletSection inlet{};
  TimeSection time{};
  OutputSection output{};
  std::optional<SlumpFlowSection> slump_flow;  // absent: not a slump-flow scenario
  std::optional<RheometerSection> rheometer;   // absent: not a rheometer scenario
};
template <class V>
void declare_params(V& v, const Scenario*) {
  using S = Scenario;
  v.text(&S::name, {"name", ParamUnit::kNone, {}, "names the outputs", true});
  v.integer(&S::seed, {"seed", ParamUnit::kNone, closed_range(0.0, core::kNoLimit),
                       "random generator seed (same seed, same cast)"});
  v.integer(&S::threads, {"threads", ParamUnit::kNone, closed_range(0, 4096), "worker threads; 0: all cores"});
  v.section(&S::mix, {"mix", "Table 1 of the reference paper, kg per m3 of concrete", true});
  v.section(&S::gradation, {"gradation", "the element cores and their paste layer (docs/model.md §1)"});
  v.section(&S::fibre, {"fibre", "the steel fibre (Table 2)"});
  v.section(&S::contact, {"contact", "contact laws (Table 3, Fig. 5; docs/model.md §2); defaults: the engine's (src/core/params.h)"});
  v.section(&S::formwork, {"formwork", "the mould; origin at a bottom corner, z up", true});
  v.section(&S::inlet, {"inlet", "where and how the concrete enters (docs/model.md §1)", true});
  v.section(&S::time, {"time", "time step and end of the cast", true});
  v.section(&S::output, {"output", "snapshots, images and the orientation field"});
  v.optional_section(&S::slump_flow, {"slump_flow", "the slump-flow test (EN 12350-8), read by sfrscc_slump only"},
                     Presence::kOmitted);
  v.optional_section(&S::rheometer, {"rheometer", "the virtual rheometer's shear cell, read by sfrscc_rheometer only"},
                     Presence::kOmitted);
}

// Exact comparison of every declared parameter (numbers with ==): the round trip must be lossless.
bool operator==(const MixSection& a, const MixSection& b);
bool operator==(const GradationFraction& a, const GradationFraction& b);
bool operator==(const GradationSection& a, const GradationSection& b);
bool operator==(const FibreSection& a, const FibreSection& b);
bool operator==(const ContactSection& a, const ContactSection& b);
bool operator==(const BarSection& a, const BarSection& b);
bool operator==(const BlockSection& a, const BlockSection& b);
bool operator==(const FormworkSection& a, const FormworkSection& b);
bool operator==(const PourStep& a, const PourStep& b);
bool operator==(const InletSection& a, const InletSection& b);
bool operator==(const TimeSection& a, const TimeSection& b);
bool operator==(const ExperimentalEta& a, const ExperimentalEta& b);
bool operator==(const OutputSection& a, const OutputSection& b);
bool operator==(const SlumpFlowSection& a, const SlumpFlowSection& b);
bool operator==(const RheometerSection& a, const RheometerSection& b);
bool operator==(const Scenario& a, const Scenario& b);
inline bool operator!=(const Scenario& a, const Scenario& b) { return !(a == b); }

// Reads and validates a scenario file. Throws ScenarioError (one line, see above).
Scenario load_scenario(const std::string& path);
// The same from text; name_for_messages stands for FILE in the error messages.
Scenario parse_scenario(const std::string& yaml_text, const std::string& name_for_messages);
// The resolved scenario: every key explicit, in file units; parse_scenario(to_yaml(s)) == s.
std::string to_yaml(const Scenario& scenario);
// The reference of every key (docs/scenario.md), generated from the declarations: key, unit,
// default, allowed values and doc, section by section.
std::string scenario_reference_markdown();

}  // namespace sfrscc::io
