// Scenario files: one YAML file describes a cast (interfaces.md "A cast is described by one
// scenario file"). Plain data, SI units inside (m, kg, s, N, rad, m³/s). The file uses mm, L,
// L/s, degrees and kg/m³ where users think in them, always with the unit in the key name
// (`paste_layer_mm`), converted once here at load (model.md: "converted once at load").
//
// io stays independent of the engine: ContactSection mirrors src/core/params.h field by field
// (same names, same defaults) without including it; the apps layer maps one onto the other
// and also converts the physical inputs (paste yield stress, plastic viscosity, contact time
// and restitution) into raw law parameters. This file only parses and range-checks them.
//
// Every key, its unit and its allowed range: launch_free_scripts/scenarios/reference.yaml.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sfrscc::io {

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
  double sand_0_5_kg_per_m3 = 1325.0;      // granite, part of the mortar (model.md §1)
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

// How element core diameters are drawn inside one fraction's [d_min, d_max].
enum class SizeDistribution {
  kMassUniform,    // equal mass per diameter interval (a straight line on a grading curve)
  kNumberUniform,  // equal number of cores per diameter interval
};

// One fraction of element cores (model.md §1: cores follow the coarse gradation of the mix,
// gravel 10–20 mm and sand 5–10 mm; the 0–5 mm sand belongs to the mortar).
struct GradationFraction {
  std::string name;
  double d_min_m = 0.0;
  double d_max_m = 0.0;
  MixComponent mix_component = MixComponent::kGravel10To20;  // which Table 1 entry gives its mass
  double density_kg_per_m3 = 2650.0;                         // granite
  SizeDistribution distribution = SizeDistribution::kMassUniform;
};

struct GradationSection {
  std::vector<GradationFraction> fractions = default_fractions();
  // δ_p, the paste (mortar) layer around every core: outer radius R = r_c + δ_p. Filling the
  // mould needs δ_p ≈ 2.7–3.1 mm (model.md §1).
  double paste_layer_m = 3.0 / 1000.0;
  // Scale the element density so that the total mass equals the mix's (the shells hold ≈45 %
  // of the volume against ≈85 % mortar in reality, model.md §1).
  bool scale_density_to_mix = true;

  static std::vector<GradationFraction> default_fractions();
};

enum class FibreShape { kHooked4d, kStraight };

// Which wire length turns the dosage (kg/m³) into a fibre count (model.md §1): the 60 mm
// straight wire (0.208 g: 973 / 1,460 / 1,946 fibres at 60 / 90 / 120 kg/m³ in the 150 mm
// cube) or the developed length of the hooked fibre (942 / 1,413 / 1,884).
enum class FibreCountConvention { kStraightWire, kDevelopedLength };

// Hook of the Dramix-type 4D fibre; not given in the paper, so a parameter (model.md §1:
// three bends per end, ±40°, segments 2.2 / 2.0 / 1.8 mm from the shaft outwards).
struct HookSection {
  double bend_angle_rad = 40.0 * kRadiansPerDegree;
  std::vector<double> segments_m = {2.2 / 1000.0, 2.0 / 1000.0, 1.8 / 1000.0};
};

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

// ---- contact: a mirror of src/core/params.h (same field names and defaults) ----

// Which form a Kelvin law was given in: raw k_n/C_n, or a contact time and a restitution
// coefficient (k = m*(π² + ln²e)/t_c², C = −2m*·ln e/t_c, model.md §2; the effective mass m*
// is known only to the apps layer, which does the conversion).
enum class KelvinForm { kRaw, kContactTime };

struct KelvinSection {
  double k_n_N_per_m = 1.0e4;
  double c_n_N_s_per_m = 0.5;
  KelvinForm form = KelvinForm::kRaw;
  double contact_time_s = 0.0;  // form kContactTime only
  double restitution = 0.0;     // form kContactTime only
};

struct SixZoneSection {
  KelvinSection kelvin{};
  double k_aggregate_N_per_m = 1.0e5;
  double bridge_yield_stress_Pa = 30.0;
  double bridge_volume_fraction = 0.05;
  double bridge_peak_force_N = -1.0;       // <= 0: F_B1 from the neck formula
  double bridge_tail_ratio = 0.5;          // F_B2 / F_B1
  double bridge_plateau_fraction = 0.1;    // zone C length / (S_rup - 2 delta_p)
  double bridge_tail_start_fraction = 0.6;  // (S_D - 2 delta_p) / (S_rup - 2 delta_p)
};

struct BinghamSection {
  double bond_n_N = 5.0e-5;
  double c_n_N_s_per_m = 0.02;
  double k_num_N_per_m = 2.0e3;
  double tension_fraction = 0.0;
  double paste_film_m = 0.0;      // clump–clump, clump–wall: paste film (ball–clump: the layer)
  double k_hard_N_per_m = 2.0e4;  // hard limit behind the paste (core, steel, formwork)
};

struct BinghamHookeSection {
  double k_s_N_per_m = 5.0e3;
  double c_s_N_s_per_m = 0.2;
  double bond_s_N = 3.0e-3;
};

// The mortar between the elements as a drag field on the fibres (core::MortarDragParams,
// core/mortar.h). viscosity_Pa_s = 0: off, the paper's model.
struct MortarDragSection {
  double viscosity_Pa_s = 0.0;
  double cell_m = 0.0;  // 0: the elements' mean outer diameter
  double full_solid_fraction = 0.5;
  int samples_per_fibre = 9;
};

// Plain linear spring-dashpot + Coulomb law of the benchmark cases (core::LinearHookeParams).
struct LinearHookeSection {
  double k_n_N_per_m = 1.0e4;
  double k_t_N_per_m = 1.0e4 * 2.0 / 7.0;
  double mu = 0.5;
  // Absolute normal damping per pair class, in the order of core::PairClass.
  std::array<double, 5> c_n_N_s_per_m = {0, 0, 0, 0, 0};
};

enum class ContactModel { kSfrscc, kLinearHooke };

struct ContactSection {
  ContactModel model = ContactModel::kSfrscc;
  SixZoneSection ball_ball{};
  KelvinSection ball_wall{1.0e4, 0.7, KelvinForm::kRaw, 0.0, 0.0};
  BinghamSection ball_clump{5.0e-5, 0.02, 2.0e3, 1.0, 0.0, 1.0e4};
  BinghamSection clump_clump{2.0e-5, 0.01, 2.0e3, 0.0, 0.25 / 1000.0, 5.0e3};
  BinghamSection clump_wall{2.0e-5, 0.01, 2.0e3, 0.0, 0.25 / 1000.0, 1.0e4};
  BinghamHookeSection tangential_ball_ball{};
  BinghamHookeSection tangential_ball_clump{2.0e3, 0.02, 3.0e-5};
  BinghamHookeSection tangential_clump_clump{2.0e3, 0.01, 1.0e-5};
  BinghamHookeSection tangential_ball_wall{5.0e3, 0.2, 3.0e-3};
  BinghamHookeSection tangential_clump_wall{2.0e3, 0.01, 1.0e-5};
  double mu_inner = 0.7;
  double mu_outer = 0.5;
  MortarDragSection mortar_drag{};
  LinearHookeSection linear_hooke{};
  // Physical inputs of the paste (model.md §2, Love–Weber estimates); both given or neither.
  // When given, the apps layer derives the bonds and dashpots from them.
  std::optional<double> paste_yield_stress_Pa;   // τ0
  std::optional<double> plastic_viscosity_Pa_s;  // μ_p
  bool physical_rheology() const { return paste_yield_stress_Pa.has_value(); }
};

// The 150 mm cube mould: five planes (open top) or six. Origin at a bottom corner, x and y
// along the floor edges, z up (pouring face up, paper §3.1).
struct FormworkSection {
  std::array<double, 3> size_m = {0.150, 0.150, 0.150};
  bool open_top = true;
};

// One change of the pouring rate: from time_s on, the rate is rate_m3_per_s.
struct PourStep {
  double time_s = 0.0;
  double rate_m3_per_s = 0.0;
};

// Concrete enters through a circular inlet above the mould (model.md §1 "Pouring").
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
enum class InletFeed { kStream, kPackedBatch };

struct InletSection {
  InletFeed feed = InletFeed::kStream;
  std::array<double, 2> centre_m = {0.075, 0.075};  // x, y in the formwork frame
  double height_m = 0.300;                          // above the floor (z)
  double radius_m = 0.025;
  double flow_rate_m3_per_s = 1.0e-3;               // from t = 0 until the first schedule step
  std::vector<PourStep> schedule;                   // strictly increasing times
  std::optional<double> pour_volume_m3;             // empty: the formwork volume
};

struct TimeSection {
  std::optional<double> dt_s;        // empty ("auto"): from the stiffest contact (model.md §3)
  double max_time_s = 10.0;
  double settle_kinetic_energy_J = 1.0e-5;  // below this total kinetic energy the cast is settled
  double settle_hold_s = 0.5;               // ... for this long, after the pour has ended
};

// Orientation numbers measured on the specimen (inductive method, Table 4), drawn as the
// black ellipses of Fig. 7. Only C1 carries values: C2 and C3 are held out (validation.md).
struct ExperimentalEta {
  double eta_x = 0.0;
  double eta_y = 0.0;
  double eta_z = 0.0;
};

struct OutputSection {
  double snapshot_period_s = 0.1;
  bool images = true;
  int image_size_px = 1024;
  std::array<int, 3> grid = {3, 3, 3};  // regions of the orientation field along x, y, z
  std::optional<ExperimentalEta> experimental;
  bool xdmf = true;                     // XDMF sidecar next to the HDF5 cast file (ParaView)
};

// The slump-flow test (EN 12350-8, validation.md "Fresh-concrete tests"), read by sfrscc_slump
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
};

// Exact comparison of every field (numbers with ==): the round trip must be lossless.
bool operator==(const MixSection& a, const MixSection& b);
bool operator==(const GradationFraction& a, const GradationFraction& b);
bool operator==(const GradationSection& a, const GradationSection& b);
bool operator==(const FibreSection& a, const FibreSection& b);
bool operator==(const KelvinSection& a, const KelvinSection& b);
bool operator==(const SixZoneSection& a, const SixZoneSection& b);
bool operator==(const BinghamSection& a, const BinghamSection& b);
bool operator==(const BinghamHookeSection& a, const BinghamHookeSection& b);
bool operator==(const LinearHookeSection& a, const LinearHookeSection& b);
bool operator==(const ContactSection& a, const ContactSection& b);
bool operator==(const FormworkSection& a, const FormworkSection& b);
bool operator==(const PourStep& a, const PourStep& b);
bool operator==(const InletSection& a, const InletSection& b);
bool operator==(const TimeSection& a, const TimeSection& b);
bool operator==(const ExperimentalEta& a, const ExperimentalEta& b);
bool operator==(const OutputSection& a, const OutputSection& b);
bool operator==(const SlumpFlowSection& a, const SlumpFlowSection& b);
bool operator==(const Scenario& a, const Scenario& b);
inline bool operator!=(const Scenario& a, const Scenario& b) { return !(a == b); }

// Reads and validates a scenario file. Throws ScenarioError (one line, see above).
Scenario load_scenario(const std::string& path);
// The same from text; name_for_messages stands for FILE in the error messages.
Scenario parse_scenario(const std::string& yaml_text, const std::string& name_for_messages);
// The resolved scenario: every key explicit, in file units; parse_scenario(to_yaml(s)) == s.
std::string to_yaml(const Scenario& scenario);

}  // namespace sfrscc::io
