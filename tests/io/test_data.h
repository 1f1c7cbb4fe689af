// Deterministic cast-file contents shared by the tests and the kill -9 child process, so the
// test can regenerate what the child wrote and compare bit for bit.
#pragma once

#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

#include "io/cast_file.h"

namespace sfrscc::io::test {

inline uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Any 64-bit pattern as a double: NaNs with payloads, infinities, subnormals, -0.
inline double bits_as_double(uint64_t seed) {
  const uint64_t bits = splitmix64(seed);
  double value = 0.0;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

// A finite value in [0, scale).
inline double uniform(uint64_t seed, double scale) {
  return scale * static_cast<double>(splitmix64(seed) >> 11) * 0x1.0p-53;
}

inline Array filled(std::vector<uint64_t> shape, std::string units, uint64_t seed, bool any_bits,
                    double scale = 1.0) {
  uint64_t count = 1;
  for (const uint64_t n : shape) count *= n;
  Array array{std::move(shape), std::vector<double>(count), std::move(units)};
  for (uint64_t i = 0; i < count; ++i) {
    array.data[i] = any_bits ? bits_as_double(seed * 1000003u + i) : uniform(seed * 1000003u + i, scale);
  }
  return array;
}

// A snapshot with the standard arrays of n elements and m fibres plus extras.
inline Snapshot test_snapshot(std::size_t index, uint64_t n, uint64_t m) {
  Snapshot s;
  s.time_s = 0.05 * static_cast<double>(index + 1);
  s.step = static_cast<int64_t>(1000 * (index + 1));
  const uint64_t seed = 100 * index;
  s.arrays[cast_paths::kElementPosition] = filled({n, 3}, "m", seed + 1, false, 0.15);
  s.arrays[cast_paths::kElementVelocity] = filled({n, 3}, "m/s", seed + 2, true);
  s.arrays[cast_paths::kElementCoreRadius] = filled({n}, "m", seed + 3, false, 0.01);
  s.arrays[cast_paths::kElementOuterRadius] = filled({n}, "m", seed + 4, false, 0.013);
  s.arrays[cast_paths::kFibreCentroid] = filled({m, 3}, "m", seed + 5, false, 0.15);
  s.arrays[cast_paths::kFibreQuaternion] = filled({m, 4}, "1", seed + 6, true);
  s.arrays[cast_paths::kFibreDirection] = filled({m, 3}, "1", seed + 7, false);
  s.arrays[cast_paths::kFibreVelocity] = filled({m, 3}, "m/s", seed + 8, true);
  s.arrays["orientation/tensor"] = filled({27, 3, 3}, "1", seed + 9, false);
  return s;
}

inline RestartState test_restart(std::size_t index) {
  RestartState r;
  r.u64["index"] = {index};
  r.u64["rng_state"] = {splitmix64(index), UINT64_MAX, 0};
  r.i64["step"] = {static_cast<int64_t>(1000 * (index + 1)), INT64_MIN, INT64_MAX, -1};
  r.i64["empty"] = {};
  r.f64["contact_history"] = filled({3000}, "1", 7777 + index, true).data;
  r.f64["pour_state"] = {0.5 * static_cast<double>(index), -0.0, 5e-324};
  r.text["note"] = "restart " + std::to_string(index) + " \xCE\xB4_p = 3 mm";  // UTF-8
  return r;
}

inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Empty when equal bit for bit, else what differs.
inline std::string snapshot_difference(const Snapshot& a, const Snapshot& b) {
  std::ostringstream why;
  if (std::memcmp(&a.time_s, &b.time_s, sizeof a.time_s) != 0) why << "time_s; ";
  if (a.step != b.step) why << "step; ";
  if (a.arrays.size() != b.arrays.size()) why << "array count " << a.arrays.size() << " vs " << b.arrays.size() << "; ";
  for (const auto& [path, array] : a.arrays) {
    const auto other = b.arrays.find(path);
    if (other == b.arrays.end()) {
      why << path << " missing; ";
    } else if (array.shape != other->second.shape || array.units != other->second.units ||
               !same_bits(array.data, other->second.data)) {
      why << path << " differs; ";
    }
  }
  return why.str();
}

inline std::string restart_difference(const RestartState& a, const RestartState& b) {
  std::ostringstream why;
  if (a.f64.size() != b.f64.size()) why << "f64 count; ";
  for (const auto& [name, values] : a.f64) {
    const auto other = b.f64.find(name);
    if (other == b.f64.end() || !same_bits(values, other->second)) why << "f64 " << name << "; ";
  }
  if (a.i64 != b.i64) why << "i64; ";
  if (a.u64 != b.u64) why << "u64; ";
  if (a.text != b.text) why << "text; ";
  return why.str();
}

}  // namespace sfrscc::io::test
