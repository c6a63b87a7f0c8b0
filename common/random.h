#pragma once
// Deterministic random numbers and seed derivation, identical on every platform
// (std distributions are implementation-defined, so we use our own).
#include <cmath>
#include <cstdint>
#include <string_view>

namespace set {

inline uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Episode seed = hash(purpose, seed, index), so collect, tune and eval never share an episode.
inline uint64_t derive_seed(std::string_view purpose, uint64_t seed, uint64_t index) {
  uint64_t h = 0xCBF29CE484222325ull;  // FNV-1a over the purpose string
  for (char c : purpose) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001B3ull;
  return splitmix64(splitmix64(h ^ splitmix64(seed)) ^ splitmix64(index + 0x632BE59BD9B4E019ull));
}

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) : state_(splitmix64(seed)) {}
  uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return (next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double symmetric(double scale) { return uniform(-scale, scale); }
  double normal() {  // Box-Muller
    double u1 = uniform(), u2 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  int index(int n) { return static_cast<int>(uniform() * n); }
  // The whole generator state, for checkpoints that resume a run bit-identically.
  uint64_t state() const { return state_; }
  void set_state(uint64_t state) { state_ = state; }

 private:
  uint64_t state_;
};

}  // namespace set
