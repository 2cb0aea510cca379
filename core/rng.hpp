#pragma once
// Seeded, portable random numbers. One stream per component, derived from the
// scenario seed and the component's name, so adding a component or drawing more
// numbers in one never shifts another's sequence. The samplers are written out
// here (xoshiro256** + Box-Muller) rather than taken from <random>'s
// distributions, whose output differs between standard libraries.
// There is no global generator; a component owns its Rng.
#include <cstdint>
#include <string_view>

namespace valvesim {

class Rng {
 public:
  /// The stream named `stream` of the experiment seeded with `seed`.
  Rng(std::uint64_t seed, std::string_view stream);

  std::uint64_t NextU64();
  /// Uniform in [0, 1), 53 random bits.
  double Uniform();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi);
  /// Uniform integer in [0, n); n > 0. Unbiased (rejection).
  std::uint64_t UniformIndex(std::uint64_t n);
  /// Standard normal sample.
  double Normal();
  /// Normal with the given mean and standard deviation (stddev >= 0).
  double Normal(double mean, double stddev);

 private:
  std::uint64_t s_[4];
  double spare_normal_ = 0.0;
  bool has_spare_ = false;
};

/// 64-bit FNV-1a of a string: a stable name hash (independent of std::hash).
std::uint64_t StableHash(std::string_view text);

}  // namespace valvesim
