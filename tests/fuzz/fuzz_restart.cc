// libFuzzer harness: the restart restore (sim::Cast::restore) on edited restart states. The
// input does not replace the state byte for byte (almost every such state would fail its first
// check); it is a list of edits of a real one, the tiny cast of the apps tests mid-pour with two
// inlet commands in its record: set a
// value (any double or integer, or a near copy of the old one), resize or remove an entry, copy
// one value over another. The cast then steps a few times. A state is either restored or
// refused with std::invalid_argument, and a restored one steps or stops with
// core::NumericalError; anything else (a crash, a sanitizer report, an abort inside the broad
// phase, another exception, an endless step) is a bug.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>

#include "sim/cast.h"
#include "tiny_scenario.h"

namespace {

using sfrscc::sim::Cast;
namespace io = sfrscc::io;

const io::Scenario& scenario() {
  static const io::Scenario s = io::parse_scenario(sfrscc::sim::test_scenes::kTinyScenario, "tiny.yaml");
  return s;
}
const std::string& scenario_yaml() {
  static const std::string y = io::to_yaml(scenario());
  return y;
}

// The tiny cast 0.06 s in: elements, fibres and contacts in the world, still pouring.
const io::RestartState& base_state() {
  static const io::RestartState state = [] {
    Cast cast(scenario(), scenario_yaml());
    // Inlet commands in the record (inlet_commands, inlet_command_fields): one past, one to come.
    sfrscc::sim::InletCommand slower;
    slower.time_s = 0.02;
    slower.flow_rate_m3_per_s = 0.5 * scenario().inlet.flow_rate_m3_per_s;
    slower.pouring = true;
    cast.command_inlet(slower);
    sfrscc::sim::InletCommand moved;
    moved.time_s = 0.08;
    moved.centre_m = Eigen::Vector2d(scenario().inlet.centre_m[0], scenario().inlet.centre_m[1]);
    moved.velocity_m_per_s = Eigen::Vector2d(0.01, 0.0);
    cast.command_inlet(moved);
    cast.advance(int64_t(0.06 / cast.time_step_s()));
    return cast.restart_state();
  }();
  return state;
}

template <typename Map>
typename Map::iterator pick(Map& m, FuzzedDataProvider& p) {
  auto it = m.begin();
  if (m.empty()) return it;
  std::advance(it, p.ConsumeIntegralInRange<size_t>(0, m.size() - 1));
  return it;
}

template <typename T>
T new_value(FuzzedDataProvider& p, T old) {
  if constexpr (std::is_floating_point_v<T>) {
    switch (p.ConsumeIntegralInRange(0, 3)) {
      case 0: return p.ConsumeFloatingPoint<T>();
      case 1: return old * p.ConsumeFloatingPointInRange<T>(-2, 2);
      case 2: return old + p.ConsumeFloatingPointInRange<T>(-1e-3, 1e-3);
      default: return p.ConsumeProbability<T>();
    }
  } else {
    switch (p.ConsumeIntegralInRange(0, 2)) {
      case 0: return p.ConsumeIntegral<T>();
      case 1: return T(old + p.ConsumeIntegralInRange<int>(-3, 3));
      default: return T(p.ConsumeIntegralInRange<int>(-2, 64));
    }
  }
}

template <typename Map>
void edit(Map& m, FuzzedDataProvider& p) {
  auto it = pick(m, p);
  if (it == m.end()) return;
  auto& v = it->second;
  switch (p.ConsumeIntegralInRange(0, 3)) {
    case 0:
      if (!v.empty()) {
        const size_t i = p.ConsumeIntegralInRange<size_t>(0, v.size() - 1);
        v[i] = new_value(p, v[i]);
      }
      break;
    case 1: v.resize(p.ConsumeIntegralInRange<size_t>(0, 2 * v.size() + 8)); break;
    case 2: m.erase(it); break;
    default:
      if (!v.empty()) v[p.ConsumeIntegralInRange<size_t>(0, v.size() - 1)] = v[p.ConsumeIntegralInRange<size_t>(0, v.size() - 1)];
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider p(data, size);
  io::RestartState r = base_state();
  const int edits = p.ConsumeIntegralInRange(0, 6);
  for (int k = 0; k < edits && p.remaining_bytes() > 0; ++k) {
    switch (p.ConsumeIntegralInRange(0, 3)) {
      case 0: edit(r.f64, p); break;
      case 1: edit(r.i64, p); break;
      case 2: edit(r.u64, p); break;
      default: {
        auto it = pick(r.text, p);
        if (it != r.text.end()) it->second = p.ConsumeRandomLengthString(64);
      }
    }
  }
  // Building a cast is most of an input's time (the fibre geometry's effective-mass
  // eigenvalues) and most states are refused; a refused state leaves the cast as it was
  // (Cast::restore checks everything before it changes anything), so one fresh cast serves
  // every input until a state is restored into it, and the next input gets a new one. Should a
  // refusal leave anything behind, the next restore into that cast fails its "fresh cast only"
  // check with std::logic_error, which this harness reports like any other escape.
  static std::unique_ptr<Cast> fresh;
  if (fresh == nullptr) fresh = std::make_unique<Cast>(scenario(), scenario_yaml());
  try {
    fresh->restore(r);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const std::unique_ptr<Cast> cast = std::move(fresh);
  try {
    cast->advance(3);
  } catch (const sfrscc::core::NumericalError&) {
  }
  return 0;
}
