// Scenario parsing and writing (see scenario.h). The parser is strict on purpose: a typo in a
// key or a unit mistake (mm given where m was meant) should stop the cast before it starts,
// with one line that names the file, the line, the key, the value and what is allowed.
#include "io/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <set>
#include <sstream>
#include <tuple>
#include <utility>

namespace sfrscc::io {

std::string mix_component_name(MixComponent component) {
  switch (component) {
    case MixComponent::kCement: return "cement";
    case MixComponent::kSand0To5: return "sand_0_5";
    case MixComponent::kSand5To10: return "sand_5_10";
    case MixComponent::kGravel10To20: return "gravel_10_20";
    case MixComponent::kWater: return "water";
    case MixComponent::kSuperplasticizer: return "superplasticizer";
    case MixComponent::kActivator: return "activator";
    case MixComponent::kFibres: return "fibres";
  }
  return "unknown";
}

double MixSection::component_kg_per_m3(MixComponent component) const {
  switch (component) {
    case MixComponent::kCement: return cement_kg_per_m3;
    case MixComponent::kSand0To5: return sand_0_5_kg_per_m3;
    case MixComponent::kSand5To10: return sand_5_10_kg_per_m3;
    case MixComponent::kGravel10To20: return gravel_10_20_kg_per_m3;
    case MixComponent::kWater: return water_kg_per_m3;
    case MixComponent::kSuperplasticizer: return superplasticizer_kg_per_m3;
    case MixComponent::kActivator: return activator_kg_per_m3;
    case MixComponent::kFibres: return fibres_kg_per_m3;
  }
  return 0.0;
}

double MixSection::total_kg_per_m3() const {
  return cement_kg_per_m3 + sand_0_5_kg_per_m3 + sand_5_10_kg_per_m3 + gravel_10_20_kg_per_m3 +
         water_kg_per_m3 + superplasticizer_kg_per_m3 + activator_kg_per_m3 + fibres_kg_per_m3;
}

std::vector<GradationFraction> GradationSection::default_fractions() {
  // model.md §1: the cores follow the coarse gradation of Table 1 (gravel 10–20 mm and sand
  // 5–10 mm, both granite, 2,650 kg/m³).
  return {
      {"gravel", 10.0 / 1000.0, 20.0 / 1000.0, MixComponent::kGravel10To20, 2650.0,
       SizeDistribution::kMassUniform},
      {"coarse_sand", 5.0 / 1000.0, 10.0 / 1000.0, MixComponent::kSand5To10, 2650.0,
       SizeDistribution::kMassUniform},
  };
}

namespace {

// ---------------------------------------------------------------- numbers and units

// Shortest decimal text that reads back to exactly the same double (std::to_chars), so that
// to_yaml -> parse is lossless. PyYAML (YAML 1.1) takes "1e-05" for a string, so an exponent
// form gets a mantissa dot: "1.0e-05".
std::string shortest_text(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, result.ptr);
  const auto e = text.find('e');
  if (e != std::string::npos && text.find('.') == std::string::npos) text.insert(e, ".0");
  return text;
}

// A unit of the file and its conversion to SI. The conversions are the only place where
// file units meet SI values; defaults in scenario.h use the same expressions (v / 1000.0,
// v * kRadiansPerDegree) so that a default and the same number read from a file are equal.
struct Unit {
  const char* name;
  double (*to_si)(double);
  double (*from_si)(double);
};
double identity(double v) { return v; }
double per_thousand(double v) { return v / 1000.0; }
double times_thousand(double v) { return v * 1000.0; }
double degrees_to_radians(double v) { return v * kRadiansPerDegree; }
double radians_to_degrees(double v) { return v / kRadiansPerDegree; }

const Unit kDimensionless{"", identity, identity};
const Unit kMillimetre{"mm", per_thousand, times_thousand};
const Unit kLitre{"L", per_thousand, times_thousand};
const Unit kLitrePerSecond{"L/s", per_thousand, times_thousand};
const Unit kMillimetrePerSecond{"mm/s", per_thousand, times_thousand};
const Unit kDegree{"deg", degrees_to_radians, radians_to_degrees};
const Unit kSecond{"s", identity, identity};
const Unit kKgPerM3{"kg/m3", identity, identity};
const Unit kNewton{"N", identity, identity};
const Unit kNPerM{"N/m", identity, identity};
const Unit kNsPerM{"N s/m", identity, identity};
const Unit kPascal{"Pa", identity, identity};
const Unit kPascalSecond{"Pa s", identity, identity};
const Unit kJoule{"J", identity, identity};

// The file value of an SI value: the shortest text t with to_si(parse(t)) == si exactly.
// Values read from a file always have one (the number the user wrote); the search covers the
// few neighbouring doubles that the inverse conversion may land on instead.
std::string file_text(double si, const Unit& unit) {
  if (unit.to_si == identity) return shortest_text(si);
  const double guess = unit.from_si(si);
  std::string best;
  double up = guess;
  double down = guess;
  for (int ulp = 0; ulp <= 16; ++ulp) {
    for (const double candidate : {up, down}) {
      if (unit.to_si(candidate) != si) continue;
      std::string text = shortest_text(candidate);
      if (best.empty() || text.size() < best.size()) best = std::move(text);
    }
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
  }
  return best.empty() ? shortest_text(guess) : best;
}

struct Range {
  double lo;
  double hi;
  bool lo_open = false;
  bool hi_open = false;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string text() const {
    return std::string(lo_open ? "(" : "[") + bound_text(lo) + ", " + bound_text(hi) + (hi_open ? ")" : "]");
  }
  // Whole bounds as integers ("100000", not "1.0e+05"), unless they are huge.
  static std::string bound_text(double v) {
    if (v == std::floor(v) && std::fabs(v) < 1.0e9) return std::to_string(static_cast<long long>(v));
    return shortest_text(v);
  }
};
Range closed(double lo, double hi) { return {lo, hi, false, false}; }
Range above(double lo, double hi) { return {lo, hi, true, false}; }  // (lo, hi]

std::string number_allowed(const Range& range, const Unit& unit) {
  std::string text = "number in " + range.text();
  if (unit.name[0] != '\0') text += std::string(" ") + unit.name;
  return text;
}

// Strict YAML scalars: a plain (unquoted) scalar that is entirely a decimal number. A quoted
// "425" is a string in YAML and is refused, as are inf and nan.
bool is_plain_scalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "?"; }

bool parse_double(const YAML::Node& node, double& out) {
  if (!is_plain_scalar(node)) return false;
  std::string text = node.Scalar();
  if (text.empty() || text.find_first_not_of("0123456789+-.eE") != std::string::npos) return false;
  if (text[0] == '+') text.erase(0, 1);
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) return false;
  if (!std::isfinite(value)) return false;
  out = value;
  return true;
}

template <typename T>
bool parse_integer(const YAML::Node& node, T& out) {
  if (!is_plain_scalar(node)) return false;
  std::string text = node.Scalar();
  if (!text.empty() && text[0] == '+') text.erase(0, 1);
  if (text.empty() || text.find_first_not_of("0123456789-") != std::string::npos) return false;
  T value{};
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) return false;
  out = value;
  return true;
}

// The value as the user wrote it, on one line (flow style for lists and mappings).
std::string render(const YAML::Node& node) {
  std::string text;
  if (!node.IsDefined()) {
    text = "(missing)";
  } else if (node.IsNull()) {
    text = "null";
  } else if (node.IsScalar()) {
    text = node.Scalar();
  } else {
    YAML::Emitter emitter;
    emitter.SetSeqFormat(YAML::Flow);
    emitter.SetMapFormat(YAML::Flow);
    emitter << node;
    text = emitter.c_str();
  }
  std::string one_line;
  for (const char c : text) {
    if (c == '\n') {
      one_line += "\\n";
    } else if (c == '\r') {
      one_line += "\\r";
    } else {
      one_line += c;
    }
  }
  constexpr std::size_t kMaxChars = 80;
  if (one_line.size() > kMaxChars) one_line = one_line.substr(0, kMaxChars) + "...";
  return one_line;
}

int line_of(const YAML::Node& node, int fallback) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : fallback;
}

[[noreturn]] void fail(const std::string& file, int line, const std::string& key,
                       const std::string& value, const std::string& allowed) {
  std::ostringstream message;
  message << file << ':' << line << ": key '" << key << "' = " << value << ": allowed "
          << allowed;
  throw ScenarioError(message.str());
}

// ---------------------------------------------------------------- mapping reader

enum class Need { kOptional, kRequired };

// One YAML mapping (a section). The constructor rejects unknown and duplicate keys first, so
// that a misspelt required key is reported as unknown rather than as missing.
class MapReader {
 public:
  struct Entry {
    std::string key;
    YAML::Node value;
    int line;
  };

  MapReader(const std::string& file, const YAML::Node& node, std::string path, int line,
            std::initializer_list<const char*> keys)
      : file_(file), path_(std::move(path)), line_(line), keys_(keys.begin(), keys.end()) {
    if (node.IsNull()) return;  // "section:" with nothing: all defaults
    for (auto it = node.begin(); it != node.end(); ++it) {
      const int key_line = line_of(it->first, line_);
      if (!it->first.IsScalar()) {
        fail(file_, key_line, key_path("?"), render(it->first), "a plain key: " + key_list());
      }
      const std::string key = it->first.Scalar();
      if (std::find(keys_.begin(), keys_.end(), key) == keys_.end()) {
        fail(file_, key_line, key_path(key), render(it->second), "keys: " + key_list());
      }
      if (find(key) != nullptr) {
        fail(file_, key_line, key_path(key), render(it->second), "each key once (duplicate key)");
      }
      entries_.push_back({key, it->second, key_line});
    }
  }

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  std::string key_path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }

  // The entry of a declared key, or nullptr when the file does not give it.
  const Entry* find(const std::string& key) const {
    for (const Entry& entry : entries_) {
      if (entry.key == key) return &entry;
    }
    return nullptr;
  }
  const Entry* get(const char* key) const {
    if (std::find(keys_.begin(), keys_.end(), std::string(key)) == keys_.end()) {
      throw std::logic_error(std::string("scenario parser reads undeclared key ") + key);
    }
    return find(key);
  }

  [[noreturn]] void fail_at(const Entry& entry, const std::string& allowed) const {
    fail(file_, entry.line, key_path(entry.key), render(entry.value), allowed);
  }
  [[noreturn]] void fail_missing(const char* key, const std::string& allowed) const {
    fail(file_, line_, key_path(key), "(missing)", allowed + " (required)");
  }

 private:
  std::string key_list() const {
    std::string text;
    for (const std::string& key : keys_) text += (text.empty() ? "" : ", ") + key;
    return text;
  }

  std::string file_;
  std::string path_;
  int line_;
  std::vector<std::string> keys_;
  std::vector<Entry> entries_;
};

// Looks a key up; fails if it is required and absent. nullptr: absent (keep the default).
const MapReader::Entry* lookup(const MapReader& r, const char* key, Need need,
                               const std::string& allowed) {
  const MapReader::Entry* entry = r.get(key);
  if (entry == nullptr && need == Need::kRequired) r.fail_missing(key, allowed);
  return entry;
}

void read_number(const MapReader& r, const char* key, const Range& range, const Unit& unit,
                 double& out, Need need = Need::kOptional) {
  const std::string allowed = number_allowed(range, unit);
  const MapReader::Entry* entry = lookup(r, key, need, allowed);
  if (entry == nullptr) return;
  double value = 0.0;
  if (!parse_double(entry->value, value) || !range.contains(value)) r.fail_at(*entry, allowed);
  out = unit.to_si(value);
}

// A number that may also be "auto" (computed by the program) or null (not given).
enum class Absent { kAuto, kNull };

void read_optional_number(const MapReader& r, const char* key, const Range& range,
                          const Unit& unit, Absent absent, std::optional<double>& out) {
  const std::string allowed =
      std::string(absent == Absent::kAuto ? "auto" : "null") + " or " + number_allowed(range, unit);
  const MapReader::Entry* entry = lookup(r, key, Need::kOptional, allowed);
  if (entry == nullptr) return;
  const YAML::Node& node = entry->value;
  if (absent == Absent::kNull ? node.IsNull() : (is_plain_scalar(node) && node.Scalar() == "auto")) {
    out.reset();
    return;
  }
  double value = 0.0;
  if (!parse_double(node, value) || !range.contains(value)) r.fail_at(*entry, allowed);
  out = unit.to_si(value);
}

template <typename T>
void read_integer(const MapReader& r, const char* key, T lo, T hi, T& out,
                  Need need = Need::kOptional) {
  const std::string allowed =
      "integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const MapReader::Entry* entry = lookup(r, key, need, allowed);
  if (entry == nullptr) return;
  T value{};
  if (!parse_integer(entry->value, value) || value < lo || value > hi) r.fail_at(*entry, allowed);
  out = value;
}

void read_bool(const MapReader& r, const char* key, bool& out) {
  const std::string allowed = "true or false";
  const MapReader::Entry* entry = lookup(r, key, Need::kOptional, allowed);
  if (entry == nullptr) return;
  const YAML::Node& node = entry->value;
  if (!is_plain_scalar(node) || (node.Scalar() != "true" && node.Scalar() != "false")) {
    r.fail_at(*entry, allowed);
  }
  out = node.Scalar() == "true";
}

void read_string(const MapReader& r, const char* key, std::string& out, Need need) {
  const std::string allowed = "non-empty string";
  const MapReader::Entry* entry = lookup(r, key, need, allowed);
  if (entry == nullptr) return;
  if (!entry->value.IsScalar() || entry->value.Scalar().empty()) r.fail_at(*entry, allowed);
  out = entry->value.Scalar();
}

template <typename E>
using Choices = std::vector<std::pair<const char*, E>>;

template <typename E>
std::string choice_allowed(const Choices<E>& choices) {
  std::string text = "one of ";
  for (std::size_t i = 0; i < choices.size(); ++i) text += (i ? ", " : "") + std::string(choices[i].first);
  return text;
}

template <typename E>
void read_choice(const MapReader& r, const char* key, const Choices<E>& choices, E& out,
                 Need need = Need::kOptional) {
  const std::string allowed = choice_allowed(choices);
  const MapReader::Entry* entry = lookup(r, key, need, allowed);
  if (entry == nullptr) return;
  if (is_plain_scalar(entry->value)) {
    for (const auto& [name, value] : choices) {
      if (entry->value.Scalar() == name) {
        out = value;
        return;
      }
    }
  }
  r.fail_at(*entry, allowed);
}

template <typename E>
const char* choice_name(const Choices<E>& choices, E value) {
  for (const auto& [name, v] : choices) {
    if (v == value) return name;
  }
  return "unknown";
}

// A list of numbers of a length in [min_count, max_count]; an element out of range is
// reported with its index and its own line.
void read_number_list(const MapReader& r, const char* key, std::size_t min_count,
                      std::size_t max_count, const Range& range, const Unit& unit,
                      std::vector<double>& out, Need need = Need::kOptional) {
  const std::string element_allowed = number_allowed(range, unit);
  const std::string count_text = min_count == max_count
                                     ? std::to_string(min_count)
                                     : std::to_string(min_count) + " to " + std::to_string(max_count);
  const std::string allowed = "list of " + count_text + " numbers, each a " + element_allowed;
  const MapReader::Entry* entry = lookup(r, key, need, allowed);
  if (entry == nullptr) return;
  const YAML::Node& node = entry->value;
  if (!node.IsSequence() || node.size() < min_count || node.size() > max_count) {
    r.fail_at(*entry, allowed);
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < node.size(); ++i) {
    double value = 0.0;
    if (!parse_double(node[i], value) || !range.contains(value)) {
      fail(r.file(), line_of(node[i], entry->line), r.key_path(key) + "[" + std::to_string(i) + "]",
           render(node[i]), element_allowed);
    }
    values.push_back(unit.to_si(value));
  }
  out = std::move(values);
}

template <std::size_t N>
void read_number_array(const MapReader& r, const char* key, const Range& range, const Unit& unit,
                       std::array<double, N>& out, Need need = Need::kOptional) {
  std::vector<double> values;
  read_number_list(r, key, N, N, range, unit, values, need);
  if (!values.empty()) std::copy(values.begin(), values.end(), out.begin());
}

template <std::size_t N>
void read_int_array(const MapReader& r, const char* key, int lo, int hi, std::array<int, N>& out) {
  const std::string element_allowed =
      "integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const std::string allowed = "list of " + std::to_string(N) + " integers, each an " + element_allowed;
  const MapReader::Entry* entry = lookup(r, key, Need::kOptional, allowed);
  if (entry == nullptr) return;
  const YAML::Node& node = entry->value;
  if (!node.IsSequence() || node.size() != N) r.fail_at(*entry, allowed);
  for (std::size_t i = 0; i < N; ++i) {
    int value = 0;
    if (!parse_integer(node[i], value) || value < lo || value > hi) {
      fail(r.file(), line_of(node[i], entry->line), r.key_path(key) + "[" + std::to_string(i) + "]",
           render(node[i]), element_allowed);
    }
    out[i] = value;
  }
}

// A nested section (mapping). Empty optional: absent.
std::optional<MapReader> read_section(const MapReader& r, const char* key, Need need,
                                      std::initializer_list<const char*> keys) {
  const std::string allowed = "mapping (section)";
  const MapReader::Entry* entry = lookup(r, key, need, allowed);
  if (entry == nullptr) return std::nullopt;
  if (!entry->value.IsMap() && !entry->value.IsNull()) r.fail_at(*entry, allowed);
  return MapReader(r.file(), entry->value, r.key_path(key), entry->line, keys);
}

// A list of mappings (gradation.fractions, inlet.schedule): one reader per element.
std::vector<MapReader> read_section_list(const MapReader& r, const char* key, std::size_t min_count,
                                         std::initializer_list<const char*> keys) {
  const std::string allowed =
      "list of at least " + std::to_string(min_count) + " mappings";
  const MapReader::Entry* entry = lookup(r, key, Need::kOptional, allowed);
  std::vector<MapReader> readers;
  if (entry == nullptr) return readers;
  const YAML::Node& node = entry->value;
  if (!node.IsSequence() || node.size() < min_count) r.fail_at(*entry, allowed);
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = r.key_path(key) + "[" + std::to_string(i) + "]";
    const int line = line_of(node[i], entry->line);
    if (!node[i].IsMap()) fail(r.file(), line, path, render(node[i]), "mapping");
    readers.emplace_back(r.file(), node[i], path, line, keys);
  }
  return readers;
}

// ---------------------------------------------------------------- the sections

// Ranges shared by the contact laws (N/m, N s/m, N): positive stiffness, non-negative
// dashpots and bonds, with generous upper bounds that only catch unit slips.
const Range kStiffness = above(0.0, 1.0e12);
const Range kDamping = closed(0.0, 1.0e6);
const Range kBond = closed(0.0, 1.0e6);
const Range kFraction = closed(0.0, 1.0);
const Range kFriction = closed(0.0, 10.0);
const Range kMixContent = closed(0.0, 5000.0);

const Choices<MixComponent> kCoreComponents = {{"sand_0_5", MixComponent::kSand0To5},
                                               {"sand_5_10", MixComponent::kSand5To10},
                                               {"gravel_10_20", MixComponent::kGravel10To20}};
const Choices<SizeDistribution> kDistributions = {{"mass_uniform", SizeDistribution::kMassUniform},
                                                  {"number_uniform", SizeDistribution::kNumberUniform}};
const Choices<FibreShape> kShapes = {{"hooked_4d", FibreShape::kHooked4d},
                                     {"straight", FibreShape::kStraight}};
const Choices<FibreCountConvention> kConventions = {
    {"straight_wire", FibreCountConvention::kStraightWire},
    {"developed_length", FibreCountConvention::kDevelopedLength}};
const Choices<InletFeed> kFeeds = {{"stream", InletFeed::kStream}, {"packed_batch", InletFeed::kPackedBatch}};
const Choices<ContactModel> kModels = {{"sfrscc", ContactModel::kSfrscc},
                                       {"linear_hooke", ContactModel::kLinearHooke}};

void parse_mix(const MapReader& r, MixSection& mix) {
  read_number(r, "cement_kg_per_m3", kMixContent, kKgPerM3, mix.cement_kg_per_m3);
  read_number(r, "sand_0_5_kg_per_m3", kMixContent, kKgPerM3, mix.sand_0_5_kg_per_m3);
  read_number(r, "sand_5_10_kg_per_m3", kMixContent, kKgPerM3, mix.sand_5_10_kg_per_m3);
  read_number(r, "gravel_10_20_kg_per_m3", kMixContent, kKgPerM3, mix.gravel_10_20_kg_per_m3);
  read_number(r, "water_kg_per_m3", kMixContent, kKgPerM3, mix.water_kg_per_m3);
  read_number(r, "superplasticizer_kg_per_m3", kMixContent, kKgPerM3, mix.superplasticizer_kg_per_m3);
  read_number(r, "activator_kg_per_m3", kMixContent, kKgPerM3, mix.activator_kg_per_m3, Need::kRequired);
  read_number(r, "fibres_kg_per_m3", kMixContent, kKgPerM3, mix.fibres_kg_per_m3, Need::kRequired);
}

void parse_gradation(const MapReader& r, GradationSection& gradation) {
  const std::vector<MapReader> items = read_section_list(
      r, "fractions", 1,
      {"name", "d_min_mm", "d_max_mm", "mix_component", "density_kg_per_m3", "distribution"});
  if (!items.empty()) {
    const Range diameter = above(0.0, 200.0);
    std::vector<GradationFraction> fractions;
    std::set<std::string> names;
    std::set<MixComponent> components;
    for (const MapReader& item : items) {
      GradationFraction f;
      read_string(item, "name", f.name, Need::kRequired);
      read_number(item, "d_min_mm", diameter, kMillimetre, f.d_min_m, Need::kRequired);
      read_number(item, "d_max_mm", diameter, kMillimetre, f.d_max_m, Need::kRequired);
      read_choice(item, "mix_component", kCoreComponents, f.mix_component, Need::kRequired);
      read_number(item, "density_kg_per_m3", above(0.0, 20000.0), kKgPerM3, f.density_kg_per_m3);
      read_choice(item, "distribution", kDistributions, f.distribution);
      if (!(f.d_min_m < f.d_max_m)) {
        item.fail_at(*item.find("d_max_mm"), "number > d_min_mm = " + render(item.find("d_min_mm")->value));
      }
      if (!names.insert(f.name).second) item.fail_at(*item.find("name"), "a name not used by another fraction");
      if (!components.insert(f.mix_component).second) {
        // Two fractions drawing on the same Table 1 entry would count its mass twice.
        item.fail_at(*item.find("mix_component"), "a mix component not used by another fraction");
      }
      fractions.push_back(std::move(f));
    }
    gradation.fractions = std::move(fractions);
  }
  read_number(r, "paste_layer_mm", above(0.0, 50.0), kMillimetre, gradation.paste_layer_m);
  read_bool(r, "scale_density_to_mix", gradation.scale_density_to_mix);
}

void parse_fibre(const MapReader& r, FibreSection& fibre) {
  read_choice(r, "shape", kShapes, fibre.shape);
  read_number(r, "length_mm", above(0.0, 1000.0), kMillimetre, fibre.length_m);
  read_number(r, "diameter_mm", above(0.0, 10.0), kMillimetre, fibre.diameter_m);
  read_integer(r, "spheres", 2, 100000, fibre.spheres);
  read_number(r, "steel_density_kg_per_m3", above(0.0, 20000.0), kKgPerM3, fibre.steel_density_kg_per_m3);
  if (const auto hook = read_section(r, "hook", Need::kOptional, {"bend_angle_deg", "segments_mm"})) {
    read_number(*hook, "bend_angle_deg", {0.0, 90.0, true, true}, kDegree, fibre.hook.bend_angle_rad);
    read_number_list(*hook, "segments_mm", 1, 8, above(0.0, 100.0), kMillimetre, fibre.hook.segments_m);
  }
  double hooks_m = 0.0;
  for (const double segment_m : fibre.hook.segments_m) hooks_m += 2.0 * segment_m;
  if (fibre.shape == FibreShape::kHooked4d && !(hooks_m < fibre.length_m)) {
    // Both hooks (all segments of both ends) must fit inside the tip-to-tip length.
    const auto hook = read_section(r, "hook", Need::kOptional, {"bend_angle_deg", "segments_mm"});
    const std::string allowed = "2 x sum(hook.segments_mm) < length_mm (both hooks fit in the fibre)";
    if (hook && hook->find("segments_mm") != nullptr) hook->fail_at(*hook->find("segments_mm"), allowed);
    r.fail_at(*r.find("length_mm"), allowed);
  }
  read_choice(r, "count_convention", kConventions, fibre.count_convention);
  const std::string count_allowed = "auto or integer in [0, 100000000]";
  if (const MapReader::Entry* entry = r.get("count")) {
    int64_t count = 0;
    if (is_plain_scalar(entry->value) && entry->value.Scalar() == "auto") {
      fibre.count.reset();
    } else if (parse_integer(entry->value, count) && count >= 0 && count <= 100000000) {
      fibre.count = count;
    } else {
      r.fail_at(*entry, count_allowed);
    }
  }
}

void parse_kelvin(const MapReader& r, KelvinSection& kelvin) {
  const bool raw = r.find("k_n_N_per_m") != nullptr || r.find("c_n_N_s_per_m") != nullptr;
  const bool timed = r.find("contact_time_s") != nullptr || r.find("restitution") != nullptr;
  if (raw && timed) {
    const MapReader::Entry* entry = r.find("contact_time_s");
    if (entry == nullptr) entry = r.find("restitution");
    r.fail_at(*entry, "either k_n_N_per_m/c_n_N_s_per_m or contact_time_s/restitution, not both");
  }
  if (timed) {
    kelvin.form = KelvinForm::kContactTime;
    read_number(r, "contact_time_s", above(0.0, 10.0), kSecond, kelvin.contact_time_s, Need::kRequired);
    read_number(r, "restitution", above(0.0, 1.0), kDimensionless, kelvin.restitution, Need::kRequired);
  } else {
    kelvin.form = KelvinForm::kRaw;
    read_number(r, "k_n_N_per_m", kStiffness, kNPerM, kelvin.k_n_N_per_m);
    read_number(r, "c_n_N_s_per_m", kDamping, kNsPerM, kelvin.c_n_N_s_per_m);
  }
}

const std::initializer_list<const char*> kKelvinKeys = {"k_n_N_per_m", "c_n_N_s_per_m",
                                                         "contact_time_s", "restitution"};

void parse_six_zone(const MapReader& r, SixZoneSection& law) {
  if (const auto kelvin = read_section(r, "kelvin", Need::kOptional, kKelvinKeys)) {
    parse_kelvin(*kelvin, law.kelvin);
  }
  read_number(r, "k_aggregate_N_per_m", kStiffness, kNPerM, law.k_aggregate_N_per_m);
  read_number(r, "bridge_yield_stress_Pa", closed(0.0, 1.0e6), kPascal, law.bridge_yield_stress_Pa);
  read_number(r, "bridge_volume_fraction", above(0.0, 1.0), kDimensionless, law.bridge_volume_fraction);
  read_number(r, "bridge_peak_force_N", closed(-1.0e6, 1.0e6), kNewton, law.bridge_peak_force_N);
  read_number(r, "bridge_tail_ratio", kFraction, kDimensionless, law.bridge_tail_ratio);
  read_number(r, "bridge_plateau_fraction", {0.0, 1.0, false, true}, kDimensionless,
              law.bridge_plateau_fraction);
  read_number(r, "bridge_tail_start_fraction", {0.0, 1.0, true, true}, kDimensionless,
              law.bridge_tail_start_fraction);
  // Zone C (the plateau) must end before zone E (the tail) starts, else the law has no zone D.
  if (!(law.bridge_plateau_fraction < law.bridge_tail_start_fraction)) {
    const MapReader::Entry* entry = r.find("bridge_plateau_fraction");
    if (entry == nullptr) entry = r.find("bridge_tail_start_fraction");
    r.fail_at(*entry, "bridge_plateau_fraction < bridge_tail_start_fraction (zone C ends before E)");
  }
}

void parse_bingham(const MapReader& r, BinghamSection& law) {
  read_number(r, "bond_n_N", kBond, kNewton, law.bond_n_N);
  read_number(r, "c_n_N_s_per_m", kDamping, kNsPerM, law.c_n_N_s_per_m);
  read_number(r, "k_num_N_per_m", kStiffness, kNPerM, law.k_num_N_per_m);
  read_number(r, "tension_fraction", kFraction, kDimensionless, law.tension_fraction);
  read_number(r, "paste_film_mm", closed(0.0, 50.0), kMillimetre, law.paste_film_m);
  read_number(r, "k_hard_N_per_m", kStiffness, kNPerM, law.k_hard_N_per_m);
}

void parse_bingham_hooke(const MapReader& r, BinghamHookeSection& law) {
  read_number(r, "k_s_N_per_m", kStiffness, kNPerM, law.k_s_N_per_m);
  read_number(r, "c_s_N_s_per_m", kDamping, kNsPerM, law.c_s_N_s_per_m);
  read_number(r, "bond_s_N", kBond, kNewton, law.bond_s_N);
}

const std::initializer_list<const char*> kBinghamKeys = {"bond_n_N",         "c_n_N_s_per_m", "k_num_N_per_m",
                                                          "tension_fraction", "paste_film_mm", "k_hard_N_per_m"};
const std::initializer_list<const char*> kBinghamHookeKeys = {"k_s_N_per_m", "c_s_N_s_per_m", "bond_s_N"};

void parse_contact(const MapReader& r, ContactSection& contact) {
  read_choice(r, "model", kModels, contact.model);
  read_optional_number(r, "paste_yield_stress_Pa", above(0.0, 1.0e6), kPascal, Absent::kNull,
                       contact.paste_yield_stress_Pa);
  read_optional_number(r, "plastic_viscosity_Pa_s", above(0.0, 1.0e6), kPascalSecond, Absent::kNull,
                       contact.plastic_viscosity_Pa_s);
  if (contact.paste_yield_stress_Pa.has_value() != contact.plastic_viscosity_Pa_s.has_value()) {
    const char* given = contact.paste_yield_stress_Pa ? "paste_yield_stress_Pa" : "plastic_viscosity_Pa_s";
    r.fail_at(*r.find(given), "paste_yield_stress_Pa and plastic_viscosity_Pa_s together (or both null)");
  }
  if (const auto law = read_section(r, "ball_ball", Need::kOptional,
                                    {"kelvin", "k_aggregate_N_per_m", "bridge_yield_stress_Pa",
                                     "bridge_volume_fraction", "bridge_peak_force_N", "bridge_tail_ratio",
                                     "bridge_plateau_fraction", "bridge_tail_start_fraction"})) {
    parse_six_zone(*law, contact.ball_ball);
  }
  if (const auto law = read_section(r, "ball_wall", Need::kOptional, kKelvinKeys)) {
    parse_kelvin(*law, contact.ball_wall);
  }
  const std::pair<const char*, BinghamSection*> bingham[] = {
      {"ball_clump", &contact.ball_clump},
      {"clump_clump", &contact.clump_clump},
      {"clump_wall", &contact.clump_wall}};
  for (const auto& [key, law] : bingham) {
    if (const auto section = read_section(r, key, Need::kOptional, kBinghamKeys)) {
      parse_bingham(*section, *law);
    }
  }
  const std::pair<const char*, BinghamHookeSection*> tangential[] = {
      {"tangential_ball_ball", &contact.tangential_ball_ball},
      {"tangential_ball_clump", &contact.tangential_ball_clump},
      {"tangential_clump_clump", &contact.tangential_clump_clump},
      {"tangential_ball_wall", &contact.tangential_ball_wall},
      {"tangential_clump_wall", &contact.tangential_clump_wall}};
  for (const auto& [key, law] : tangential) {
    if (const auto section = read_section(r, key, Need::kOptional, kBinghamHookeKeys)) {
      parse_bingham_hooke(*section, *law);
    }
  }
  read_number(r, "mu_inner", kFriction, kDimensionless, contact.mu_inner);
  read_number(r, "mu_outer", kFriction, kDimensionless, contact.mu_outer);
  if (const auto md = read_section(r, "mortar_drag", Need::kOptional,
                                   {"viscosity_Pa_s", "cell_mm", "full_solid_fraction", "samples_per_fibre"})) {
    read_number(*md, "viscosity_Pa_s", closed(0.0, 1.0e6), kPascalSecond, contact.mortar_drag.viscosity_Pa_s);
    read_number(*md, "cell_mm", closed(0.0, 1000.0), kMillimetre, contact.mortar_drag.cell_m);
    read_number(*md, "full_solid_fraction", above(0.0, 2.0), kDimensionless,
                contact.mortar_drag.full_solid_fraction);
    read_integer(*md, "samples_per_fibre", 2, 100000, contact.mortar_drag.samples_per_fibre);
  }
  if (const auto law = read_section(r, "linear_hooke", Need::kOptional,
                                    {"k_n_N_per_m", "k_t_N_per_m", "mu", "c_n_N_s_per_m"})) {
    read_number(*law, "k_n_N_per_m", kStiffness, kNPerM, contact.linear_hooke.k_n_N_per_m);
    read_number(*law, "k_t_N_per_m", closed(0.0, 1.0e12), kNPerM, contact.linear_hooke.k_t_N_per_m);
    read_number(*law, "mu", kFriction, kDimensionless, contact.linear_hooke.mu);
    read_number_array(*law, "c_n_N_s_per_m", kDamping, kNsPerM, contact.linear_hooke.c_n_N_s_per_m);
  }
}

void parse_formwork(const MapReader& r, FormworkSection& formwork) {
  read_number_array(r, "size_mm", above(0.0, 100000.0), kMillimetre, formwork.size_m, Need::kRequired);
  read_bool(r, "open_top", formwork.open_top);
}

void parse_inlet(const MapReader& r, const FormworkSection& formwork, InletSection& inlet) {
  read_number_array(r, "centre_mm", closed(-100000.0, 100000.0), kMillimetre, inlet.centre_m,
                    Need::kRequired);
  // The inlet must lie over the mould's footprint (origin at a bottom corner).
  const MapReader::Entry* centre = r.find("centre_mm");
  for (std::size_t i = 0; i < 2; ++i) {
    if (!(inlet.centre_m[i] >= 0.0 && inlet.centre_m[i] <= formwork.size_m[i])) {
      fail(r.file(), line_of(centre->value[i], centre->line),
           r.key_path("centre_mm") + "[" + std::to_string(i) + "]", render(centre->value[i]),
           "number in [0, " + file_text(formwork.size_m[i], kMillimetre) +
               "] mm (over the formwork, formwork.size_mm)");
    }
  }
  read_number(r, "height_mm", above(0.0, 100000.0), kMillimetre, inlet.height_m, Need::kRequired);
  read_number(r, "radius_mm", above(0.0, 10000.0), kMillimetre, inlet.radius_m, Need::kRequired);
  read_number(r, "flow_rate_l_per_s", above(0.0, 1.0e6), kLitrePerSecond, inlet.flow_rate_m3_per_s,
              Need::kRequired);
  read_optional_number(r, "pour_volume_l", above(0.0, 1.0e9), kLitre, Absent::kAuto, inlet.pour_volume_m3);
  read_choice(r, "feed", kFeeds, inlet.feed);
  if (inlet.feed == InletFeed::kPackedBatch) {
    // The packed batch falls as one mass: its cylinder must lie over the mould's footprint, or
    // it lands on the rim.
    double room = formwork.size_m[0];
    for (std::size_t i = 0; i < 2; ++i)
      room = std::min({room, inlet.centre_m[i], formwork.size_m[i] - inlet.centre_m[i]});
    if (inlet.radius_m > room) {
      r.fail_at(*r.find("radius_mm"), "number in (0, " + file_text(room, kMillimetre) +
                                          "] mm with feed packed_batch (the batch's cylinder over the formwork)");
    }
    if (const MapReader::Entry* sched = r.find("schedule"); sched != nullptr && sched->value.size() > 0) {
      r.fail_at(*sched, "[] with feed packed_batch (the batch is released at once; the schedule is for feed stream)");
    }
  }
  const std::vector<MapReader> steps = read_section_list(r, "schedule", 0, {"t_s", "rate_l_per_s"});
  if (r.find("schedule") != nullptr) {
    std::vector<PourStep> schedule;
    for (const MapReader& item : steps) {
      PourStep step;
      read_number(item, "t_s", above(0.0, 1.0e7), kSecond, step.time_s, Need::kRequired);
      read_number(item, "rate_l_per_s", closed(0.0, 1.0e6), kLitrePerSecond, step.rate_m3_per_s,
                  Need::kRequired);
      if (!schedule.empty() && !(step.time_s > schedule.back().time_s)) {
        item.fail_at(*item.find("t_s"), "t_s > the previous step's t_s = " +
                                            shortest_text(schedule.back().time_s) + " (increasing)");
      }
      schedule.push_back(step);
    }
    inlet.schedule = std::move(schedule);
  }
}

void parse_time(const MapReader& r, TimeSection& time) {
  read_optional_number(r, "dt_s", above(0.0, 1.0), kSecond, Absent::kAuto, time.dt_s);
  read_number(r, "max_time_s", above(0.0, 1.0e7), kSecond, time.max_time_s, Need::kRequired);
  read_number(r, "settle_kinetic_energy_J", closed(0.0, 1.0e9), kJoule, time.settle_kinetic_energy_J);
  read_number(r, "settle_hold_s", closed(0.0, 1.0e7), kSecond, time.settle_hold_s);
}

void parse_output(const MapReader& r, OutputSection& output) {
  read_number(r, "snapshot_period_s", above(0.0, 1.0e7), kSecond, output.snapshot_period_s);
  read_bool(r, "images", output.images);
  read_integer(r, "image_size_px", 16, 16384, output.image_size_px);
  read_int_array(r, "grid", 1, 1000, output.grid);
  if (const MapReader::Entry* entry = r.get("experimental")) {
    if (entry->value.IsNull()) {
      output.experimental.reset();
    } else {
      const auto eta = read_section(r, "experimental", Need::kOptional, {"eta_x", "eta_y", "eta_z"});
      ExperimentalEta values;
      read_number(*eta, "eta_x", kFraction, kDimensionless, values.eta_x, Need::kRequired);
      read_number(*eta, "eta_y", kFraction, kDimensionless, values.eta_y, Need::kRequired);
      read_number(*eta, "eta_z", kFraction, kDimensionless, values.eta_z, Need::kRequired);
      output.experimental = values;
    }
  }
  read_bool(r, "xdmf", output.xdmf);
}

void parse_slump_flow(const MapReader& r, SlumpFlowSection& slump) {
  read_number(r, "cone_base_diameter_mm", above(0.0, 10000.0), kMillimetre, slump.cone_base_diameter_m);
  read_number(r, "cone_top_diameter_mm", above(0.0, 10000.0), kMillimetre, slump.cone_top_diameter_m);
  read_number(r, "cone_height_mm", above(0.0, 10000.0), kMillimetre, slump.cone_height_m);
  read_number(r, "lift_time_s", above(0.0, 60.0), kSecond, slump.lift_time_s);
  read_number(r, "fill_settle_s", closed(0.0, 100.0), kSecond, slump.fill_settle_s);
  read_number(r, "measure_diameter_mm", above(0.0, 100000.0), kMillimetre, slump.measure_diameter_m);
  read_number(r, "stop_spread_rate_mm_per_s", closed(0.0, 10000.0), kMillimetrePerSecond, slump.stop_spread_rate_m_per_s);
}

Scenario parse_root(const std::string& file, const YAML::Node& root) {
  if (!root.IsMap()) {
    fail(file, line_of(root, 1), "(root)", render(root),
         "a mapping of sections (name, mix, formwork, inlet, time, ...)");
  }
  const MapReader r(file, root, "", 1,
                    {"name", "seed", "threads", "mix", "gradation", "fibre", "contact", "formwork",
                     "inlet", "time", "output", "slump_flow"});
  Scenario s;
  read_string(r, "name", s.name, Need::kRequired);
  read_integer<uint64_t>(r, "seed", 0, std::numeric_limits<uint64_t>::max(), s.seed);
  read_integer(r, "threads", 0, 4096, s.threads);
  parse_mix(*read_section(r, "mix", Need::kRequired,
                          {"cement_kg_per_m3", "sand_0_5_kg_per_m3", "sand_5_10_kg_per_m3",
                           "gravel_10_20_kg_per_m3", "water_kg_per_m3", "superplasticizer_kg_per_m3",
                           "activator_kg_per_m3", "fibres_kg_per_m3"}),
            s.mix);
  if (const auto section = read_section(r, "gradation", Need::kOptional,
                                        {"fractions", "paste_layer_mm", "scale_density_to_mix"})) {
    parse_gradation(*section, s.gradation);
  }
  if (const auto section = read_section(r, "fibre", Need::kOptional,
                                        {"shape", "length_mm", "diameter_mm", "spheres",
                                         "steel_density_kg_per_m3", "hook", "count_convention", "count"})) {
    parse_fibre(*section, s.fibre);
  }
  if (const auto section = read_section(
          r, "contact", Need::kOptional,
          {"model", "paste_yield_stress_Pa", "plastic_viscosity_Pa_s", "ball_ball", "ball_wall",
           "ball_clump", "clump_clump", "clump_wall", "tangential_ball_ball", "tangential_ball_clump",
           "tangential_clump_clump", "tangential_ball_wall", "tangential_clump_wall", "mu_inner", "mu_outer",
           "mortar_drag", "linear_hooke"})) {
    parse_contact(*section, s.contact);
  }
  parse_formwork(*read_section(r, "formwork", Need::kRequired, {"size_mm", "open_top"}), s.formwork);
  parse_inlet(*read_section(r, "inlet", Need::kRequired,
                            {"feed", "centre_mm", "height_mm", "radius_mm", "flow_rate_l_per_s", "schedule",
                             "pour_volume_l"}),
              s.formwork, s.inlet);
  parse_time(*read_section(r, "time", Need::kRequired,
                           {"dt_s", "max_time_s", "settle_kinetic_energy_J", "settle_hold_s"}),
             s.time);
  if (const auto section = read_section(r, "output", Need::kOptional,
                                        {"snapshot_period_s", "images", "image_size_px", "grid",
                                         "experimental", "xdmf"})) {
    parse_output(*section, s.output);
  }
  if (const auto section = read_section(r, "slump_flow", Need::kOptional,
                                        {"cone_base_diameter_mm", "cone_top_diameter_mm", "cone_height_mm",
                                         "lift_time_s", "fill_settle_s", "measure_diameter_mm",
                                         "stop_spread_rate_mm_per_s"})) {
    SlumpFlowSection slump;
    parse_slump_flow(*section, slump);
    s.slump_flow = slump;
  }
  return s;
}

// ---------------------------------------------------------------- writing

class Writer {
 public:
  Writer() {
    out_.SetIndent(2);
    out_ << YAML::Comment("sfrscc_dem resolved scenario: every key explicit (see reference.yaml)");
    out_ << YAML::BeginMap;
  }
  std::string finish() {
    out_ << YAML::EndMap;
    return std::string(out_.c_str()) + "\n";
  }
  void begin(const char* key) { out_ << YAML::Key << key << YAML::Value << YAML::BeginMap; }
  void end() { out_ << YAML::EndMap; }
  void number(const char* key, double si, const Unit& unit) {
    out_ << YAML::Key << key << YAML::Value << file_text(si, unit);
  }
  void optional_number(const char* key, const std::optional<double>& si, const Unit& unit,
                       Absent absent) {
    out_ << YAML::Key << key << YAML::Value;
    if (si) {
      out_ << file_text(*si, unit);
    } else if (absent == Absent::kAuto) {
      out_ << "auto";
    } else {
      out_ << YAML::Null;
    }
  }
  void word(const char* key, const std::string& value) { out_ << YAML::Key << key << YAML::Value << value; }
  void text(const char* key, const std::string& value) {
    out_ << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << value;
  }
  void boolean(const char* key, bool value) { word(key, value ? "true" : "false"); }
  void numbers(const char* key, const double* si, std::size_t count, const Unit& unit) {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (std::size_t i = 0; i < count; ++i) out_ << file_text(si[i], unit);
    out_ << YAML::EndSeq;
  }
  YAML::Emitter& raw() { return out_; }

 private:
  YAML::Emitter out_;
};

void write_kelvin(Writer& w, const char* key, const KelvinSection& k) {
  w.begin(key);
  if (k.form == KelvinForm::kContactTime) {
    w.number("contact_time_s", k.contact_time_s, kSecond);
    w.number("restitution", k.restitution, kDimensionless);
  } else {
    w.number("k_n_N_per_m", k.k_n_N_per_m, kNPerM);
    w.number("c_n_N_s_per_m", k.c_n_N_s_per_m, kNsPerM);
  }
  w.end();
}

void write_bingham(Writer& w, const char* key, const BinghamSection& b) {
  w.begin(key);
  w.number("bond_n_N", b.bond_n_N, kNewton);
  w.number("c_n_N_s_per_m", b.c_n_N_s_per_m, kNsPerM);
  w.number("k_num_N_per_m", b.k_num_N_per_m, kNPerM);
  w.number("tension_fraction", b.tension_fraction, kDimensionless);
  w.number("paste_film_mm", b.paste_film_m, kMillimetre);
  w.number("k_hard_N_per_m", b.k_hard_N_per_m, kNPerM);
  w.end();
}

void write_bingham_hooke(Writer& w, const char* key, const BinghamHookeSection& b) {
  w.begin(key);
  w.number("k_s_N_per_m", b.k_s_N_per_m, kNPerM);
  w.number("c_s_N_s_per_m", b.c_s_N_s_per_m, kNsPerM);
  w.number("bond_s_N", b.bond_s_N, kNewton);
  w.end();
}

}  // namespace

// ---------------------------------------------------------------- equality

bool operator==(const GradationFraction& a, const GradationFraction& b) {
  return std::tie(a.name, a.d_min_m, a.d_max_m, a.mix_component, a.density_kg_per_m3, a.distribution) ==
         std::tie(b.name, b.d_min_m, b.d_max_m, b.mix_component, b.density_kg_per_m3, b.distribution);
}
bool operator==(const KelvinSection& a, const KelvinSection& b) {
  return std::tie(a.k_n_N_per_m, a.c_n_N_s_per_m, a.form, a.contact_time_s, a.restitution) ==
         std::tie(b.k_n_N_per_m, b.c_n_N_s_per_m, b.form, b.contact_time_s, b.restitution);
}
bool operator==(const SixZoneSection& a, const SixZoneSection& b) {
  return a.kelvin == b.kelvin &&
         std::tie(a.k_aggregate_N_per_m, a.bridge_yield_stress_Pa, a.bridge_volume_fraction,
                  a.bridge_peak_force_N, a.bridge_tail_ratio, a.bridge_plateau_fraction,
                  a.bridge_tail_start_fraction) ==
             std::tie(b.k_aggregate_N_per_m, b.bridge_yield_stress_Pa, b.bridge_volume_fraction,
                      b.bridge_peak_force_N, b.bridge_tail_ratio, b.bridge_plateau_fraction,
                      b.bridge_tail_start_fraction);
}
bool operator==(const BinghamSection& a, const BinghamSection& b) {
  return std::tie(a.bond_n_N, a.c_n_N_s_per_m, a.k_num_N_per_m, a.tension_fraction, a.paste_film_m,
                  a.k_hard_N_per_m) ==
         std::tie(b.bond_n_N, b.c_n_N_s_per_m, b.k_num_N_per_m, b.tension_fraction, b.paste_film_m,
                  b.k_hard_N_per_m);
}
bool operator==(const BinghamHookeSection& a, const BinghamHookeSection& b) {
  return std::tie(a.k_s_N_per_m, a.c_s_N_s_per_m, a.bond_s_N) ==
         std::tie(b.k_s_N_per_m, b.c_s_N_s_per_m, b.bond_s_N);
}
bool operator==(const LinearHookeSection& a, const LinearHookeSection& b) {
  return std::tie(a.k_n_N_per_m, a.k_t_N_per_m, a.mu, a.c_n_N_s_per_m) ==
         std::tie(b.k_n_N_per_m, b.k_t_N_per_m, b.mu, b.c_n_N_s_per_m);
}
bool operator==(const ContactSection& a, const ContactSection& b) {
  return a.model == b.model && a.ball_ball == b.ball_ball && a.ball_wall == b.ball_wall &&
         a.ball_clump == b.ball_clump && a.clump_clump == b.clump_clump && a.clump_wall == b.clump_wall &&
         a.tangential_ball_ball == b.tangential_ball_ball &&
         a.tangential_ball_clump == b.tangential_ball_clump &&
         a.tangential_clump_clump == b.tangential_clump_clump &&
         a.tangential_ball_wall == b.tangential_ball_wall &&
         a.tangential_clump_wall == b.tangential_clump_wall &&
         a.mu_inner == b.mu_inner && a.mu_outer == b.mu_outer && a.linear_hooke == b.linear_hooke &&
         a.mortar_drag.viscosity_Pa_s == b.mortar_drag.viscosity_Pa_s && a.mortar_drag.cell_m == b.mortar_drag.cell_m &&
         a.mortar_drag.full_solid_fraction == b.mortar_drag.full_solid_fraction &&
         a.mortar_drag.samples_per_fibre == b.mortar_drag.samples_per_fibre &&
         a.paste_yield_stress_Pa == b.paste_yield_stress_Pa &&
         a.plastic_viscosity_Pa_s == b.plastic_viscosity_Pa_s;
}
bool operator==(const MixSection& a, const MixSection& b) {
  return std::tie(a.cement_kg_per_m3, a.sand_0_5_kg_per_m3, a.sand_5_10_kg_per_m3,
                  a.gravel_10_20_kg_per_m3, a.water_kg_per_m3, a.superplasticizer_kg_per_m3,
                  a.activator_kg_per_m3, a.fibres_kg_per_m3) ==
         std::tie(b.cement_kg_per_m3, b.sand_0_5_kg_per_m3, b.sand_5_10_kg_per_m3,
                  b.gravel_10_20_kg_per_m3, b.water_kg_per_m3, b.superplasticizer_kg_per_m3,
                  b.activator_kg_per_m3, b.fibres_kg_per_m3);
}
bool operator==(const GradationSection& a, const GradationSection& b) {
  return a.fractions == b.fractions && a.paste_layer_m == b.paste_layer_m &&
         a.scale_density_to_mix == b.scale_density_to_mix;
}
bool operator==(const FibreSection& a, const FibreSection& b) {
  return std::tie(a.shape, a.length_m, a.diameter_m, a.spheres, a.steel_density_kg_per_m3,
                  a.hook.bend_angle_rad, a.hook.segments_m, a.count_convention, a.count) ==
         std::tie(b.shape, b.length_m, b.diameter_m, b.spheres, b.steel_density_kg_per_m3,
                  b.hook.bend_angle_rad, b.hook.segments_m, b.count_convention, b.count);
}
bool operator==(const FormworkSection& a, const FormworkSection& b) {
  return a.size_m == b.size_m && a.open_top == b.open_top;
}
bool operator==(const PourStep& a, const PourStep& b) {
  return a.time_s == b.time_s && a.rate_m3_per_s == b.rate_m3_per_s;
}
bool operator==(const InletSection& a, const InletSection& b) {
  return std::tie(a.feed, a.centre_m, a.height_m, a.radius_m, a.flow_rate_m3_per_s, a.schedule, a.pour_volume_m3) ==
         std::tie(b.feed, b.centre_m, b.height_m, b.radius_m, b.flow_rate_m3_per_s, b.schedule, b.pour_volume_m3);
}
bool operator==(const TimeSection& a, const TimeSection& b) {
  return std::tie(a.dt_s, a.max_time_s, a.settle_kinetic_energy_J, a.settle_hold_s) ==
         std::tie(b.dt_s, b.max_time_s, b.settle_kinetic_energy_J, b.settle_hold_s);
}
bool operator==(const ExperimentalEta& a, const ExperimentalEta& b) {
  return a.eta_x == b.eta_x && a.eta_y == b.eta_y && a.eta_z == b.eta_z;
}
bool operator==(const OutputSection& a, const OutputSection& b) {
  return std::tie(a.snapshot_period_s, a.images, a.image_size_px, a.grid, a.experimental, a.xdmf) ==
         std::tie(b.snapshot_period_s, b.images, b.image_size_px, b.grid, b.experimental, b.xdmf);
}
bool operator==(const SlumpFlowSection& a, const SlumpFlowSection& b) {
  return std::tie(a.cone_base_diameter_m, a.cone_top_diameter_m, a.cone_height_m, a.lift_time_s, a.fill_settle_s,
                  a.measure_diameter_m, a.stop_spread_rate_m_per_s) ==
         std::tie(b.cone_base_diameter_m, b.cone_top_diameter_m, b.cone_height_m, b.lift_time_s, b.fill_settle_s,
                  b.measure_diameter_m, b.stop_spread_rate_m_per_s);
}

bool operator==(const Scenario& a, const Scenario& b) {
  return a.name == b.name && a.seed == b.seed && a.threads == b.threads && a.mix == b.mix &&
         a.gradation == b.gradation && a.fibre == b.fibre && a.contact == b.contact &&
         a.formwork == b.formwork &&
         a.inlet == b.inlet && a.time == b.time && a.output == b.output && a.slump_flow == b.slump_flow;
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& name_for_messages) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(name_for_messages + ":" + std::to_string(e.mark.line >= 0 ? e.mark.line + 1 : 1) +
                        ": YAML syntax error: " + e.msg);
  }
  return parse_root(name_for_messages, root);
}

Scenario load_scenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ScenarioError(path + ": cannot read scenario file: " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ScenarioError(path + ": cannot read scenario file: read error");
  return parse_scenario(text.str(), path);
}

std::string to_yaml(const Scenario& s) {
  Writer w;
  w.text("name", s.name);
  w.word("seed", std::to_string(s.seed));
  w.word("threads", std::to_string(s.threads));

  w.begin("mix");
  w.number("cement_kg_per_m3", s.mix.cement_kg_per_m3, kKgPerM3);
  w.number("sand_0_5_kg_per_m3", s.mix.sand_0_5_kg_per_m3, kKgPerM3);
  w.number("sand_5_10_kg_per_m3", s.mix.sand_5_10_kg_per_m3, kKgPerM3);
  w.number("gravel_10_20_kg_per_m3", s.mix.gravel_10_20_kg_per_m3, kKgPerM3);
  w.number("water_kg_per_m3", s.mix.water_kg_per_m3, kKgPerM3);
  w.number("superplasticizer_kg_per_m3", s.mix.superplasticizer_kg_per_m3, kKgPerM3);
  w.number("activator_kg_per_m3", s.mix.activator_kg_per_m3, kKgPerM3);
  w.number("fibres_kg_per_m3", s.mix.fibres_kg_per_m3, kKgPerM3);
  w.end();

  w.begin("gradation");
  w.raw() << YAML::Key << "fractions" << YAML::Value << YAML::BeginSeq;
  for (const GradationFraction& f : s.gradation.fractions) {
    w.raw() << YAML::BeginMap;
    w.text("name", f.name);
    w.number("d_min_mm", f.d_min_m, kMillimetre);
    w.number("d_max_mm", f.d_max_m, kMillimetre);
    w.word("mix_component", mix_component_name(f.mix_component));
    w.number("density_kg_per_m3", f.density_kg_per_m3, kKgPerM3);
    w.word("distribution", choice_name(kDistributions, f.distribution));
    w.raw() << YAML::EndMap;
  }
  w.raw() << YAML::EndSeq;
  w.number("paste_layer_mm", s.gradation.paste_layer_m, kMillimetre);
  w.boolean("scale_density_to_mix", s.gradation.scale_density_to_mix);
  w.end();

  w.begin("fibre");
  w.word("shape", choice_name(kShapes, s.fibre.shape));
  w.number("length_mm", s.fibre.length_m, kMillimetre);
  w.number("diameter_mm", s.fibre.diameter_m, kMillimetre);
  w.word("spheres", std::to_string(s.fibre.spheres));
  w.number("steel_density_kg_per_m3", s.fibre.steel_density_kg_per_m3, kKgPerM3);
  w.begin("hook");
  w.number("bend_angle_deg", s.fibre.hook.bend_angle_rad, kDegree);
  w.numbers("segments_mm", s.fibre.hook.segments_m.data(), s.fibre.hook.segments_m.size(), kMillimetre);
  w.end();
  w.word("count_convention", choice_name(kConventions, s.fibre.count_convention));
  w.word("count", s.fibre.count ? std::to_string(*s.fibre.count) : "auto");
  w.end();

  const ContactSection& c = s.contact;
  w.begin("contact");
  w.word("model", choice_name(kModels, c.model));
  w.optional_number("paste_yield_stress_Pa", c.paste_yield_stress_Pa, kPascal, Absent::kNull);
  w.optional_number("plastic_viscosity_Pa_s", c.plastic_viscosity_Pa_s, kPascalSecond, Absent::kNull);
  w.begin("ball_ball");
  write_kelvin(w, "kelvin", c.ball_ball.kelvin);
  w.number("k_aggregate_N_per_m", c.ball_ball.k_aggregate_N_per_m, kNPerM);
  w.number("bridge_yield_stress_Pa", c.ball_ball.bridge_yield_stress_Pa, kPascal);
  w.number("bridge_volume_fraction", c.ball_ball.bridge_volume_fraction, kDimensionless);
  w.number("bridge_peak_force_N", c.ball_ball.bridge_peak_force_N, kNewton);
  w.number("bridge_tail_ratio", c.ball_ball.bridge_tail_ratio, kDimensionless);
  w.number("bridge_plateau_fraction", c.ball_ball.bridge_plateau_fraction, kDimensionless);
  w.number("bridge_tail_start_fraction", c.ball_ball.bridge_tail_start_fraction, kDimensionless);
  w.end();
  write_kelvin(w, "ball_wall", c.ball_wall);
  write_bingham(w, "ball_clump", c.ball_clump);
  write_bingham(w, "clump_clump", c.clump_clump);
  write_bingham(w, "clump_wall", c.clump_wall);
  write_bingham_hooke(w, "tangential_ball_ball", c.tangential_ball_ball);
  write_bingham_hooke(w, "tangential_ball_clump", c.tangential_ball_clump);
  write_bingham_hooke(w, "tangential_clump_clump", c.tangential_clump_clump);
  write_bingham_hooke(w, "tangential_ball_wall", c.tangential_ball_wall);
  write_bingham_hooke(w, "tangential_clump_wall", c.tangential_clump_wall);
  w.number("mu_inner", c.mu_inner, kDimensionless);
  w.number("mu_outer", c.mu_outer, kDimensionless);
  w.begin("mortar_drag");
  w.number("viscosity_Pa_s", c.mortar_drag.viscosity_Pa_s, kPascalSecond);
  w.number("cell_mm", c.mortar_drag.cell_m, kMillimetre);
  w.number("full_solid_fraction", c.mortar_drag.full_solid_fraction, kDimensionless);
  w.word("samples_per_fibre", std::to_string(c.mortar_drag.samples_per_fibre));
  w.end();
  w.begin("linear_hooke");
  w.number("k_n_N_per_m", c.linear_hooke.k_n_N_per_m, kNPerM);
  w.number("k_t_N_per_m", c.linear_hooke.k_t_N_per_m, kNPerM);
  w.number("mu", c.linear_hooke.mu, kDimensionless);
  w.numbers("c_n_N_s_per_m", c.linear_hooke.c_n_N_s_per_m.data(), c.linear_hooke.c_n_N_s_per_m.size(),
            kNsPerM);
  w.end();
  w.end();

  w.begin("formwork");
  w.numbers("size_mm", s.formwork.size_m.data(), s.formwork.size_m.size(), kMillimetre);
  w.boolean("open_top", s.formwork.open_top);
  w.end();

  w.begin("inlet");
  w.word("feed", choice_name(kFeeds, s.inlet.feed));
  w.numbers("centre_mm", s.inlet.centre_m.data(), s.inlet.centre_m.size(), kMillimetre);
  w.number("height_mm", s.inlet.height_m, kMillimetre);
  w.number("radius_mm", s.inlet.radius_m, kMillimetre);
  w.number("flow_rate_l_per_s", s.inlet.flow_rate_m3_per_s, kLitrePerSecond);
  w.optional_number("pour_volume_l", s.inlet.pour_volume_m3, kLitre, Absent::kAuto);
  w.raw() << YAML::Key << "schedule" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const PourStep& step : s.inlet.schedule) {
    w.raw() << YAML::BeginMap;
    w.number("t_s", step.time_s, kSecond);
    w.number("rate_l_per_s", step.rate_m3_per_s, kLitrePerSecond);
    w.raw() << YAML::EndMap;
  }
  w.raw() << YAML::EndSeq;
  w.end();

  w.begin("time");
  w.optional_number("dt_s", s.time.dt_s, kSecond, Absent::kAuto);
  w.number("max_time_s", s.time.max_time_s, kSecond);
  w.number("settle_kinetic_energy_J", s.time.settle_kinetic_energy_J, kJoule);
  w.number("settle_hold_s", s.time.settle_hold_s, kSecond);
  w.end();

  w.begin("output");
  w.number("snapshot_period_s", s.output.snapshot_period_s, kSecond);
  w.boolean("images", s.output.images);
  w.word("image_size_px", std::to_string(s.output.image_size_px));
  w.raw() << YAML::Key << "grid" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const int n : s.output.grid) w.raw() << std::to_string(n);
  w.raw() << YAML::EndSeq;
  if (s.output.experimental) {
    w.raw() << YAML::Key << "experimental" << YAML::Value << YAML::Flow << YAML::BeginMap;
    w.number("eta_x", s.output.experimental->eta_x, kDimensionless);
    w.number("eta_y", s.output.experimental->eta_y, kDimensionless);
    w.number("eta_z", s.output.experimental->eta_z, kDimensionless);
    w.raw() << YAML::EndMap;
  } else {
    w.raw() << YAML::Key << "experimental" << YAML::Value << YAML::Null;
  }
  w.boolean("xdmf", s.output.xdmf);
  w.end();
  if (s.slump_flow) {  // written only when present: cast scenarios stay as they were
    const SlumpFlowSection& f = *s.slump_flow;
    w.begin("slump_flow");
    w.number("cone_base_diameter_mm", f.cone_base_diameter_m, kMillimetre);
    w.number("cone_top_diameter_mm", f.cone_top_diameter_m, kMillimetre);
    w.number("cone_height_mm", f.cone_height_m, kMillimetre);
    w.number("lift_time_s", f.lift_time_s, kSecond);
    w.number("fill_settle_s", f.fill_settle_s, kSecond);
    w.number("measure_diameter_mm", f.measure_diameter_m, kMillimetre);
    w.number("stop_spread_rate_mm_per_s", f.stop_spread_rate_m_per_s, kMillimetrePerSecond);
    w.end();
  }
  return w.finish();
}

}  // namespace sfrscc::io
