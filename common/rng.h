#pragma once
// The one seeded random generator: every random choice in CADInspect goes through it.

#include <cstdint>
#include <random>

namespace cadinspect {

// A 64-bit Mersenne twister with explicit, portable distributions so that a seed gives the
// same numbers on every platform (std:: distributions are implementation-defined).
class Rng {
 public:
  explicit Rng(uint64_t seed = 1) : engine_(seed) {}
  void Seed(uint64_t seed) { engine_.seed(seed); }
  uint64_t NextU64() { return engine_(); }
  // Uniform in [0, 1).
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [0, n), n > 0.
  uint64_t UniformIndex(uint64_t n) { return static_cast<uint64_t>(Uniform() * static_cast<double>(n)) % n; }
  // Standard normal by Box–Muller (both values used).
  double Normal();
  double Normal(double mean, double sigma) { return mean + sigma * Normal(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace cadinspect
