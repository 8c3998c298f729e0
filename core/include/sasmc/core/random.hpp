// Replayable randomness (DESIGN.md house style 4): every random number is a pure function of
// (run seed, sample index, stream name, counter). Counter-based: the k-th draw of a stream is
// computed directly, so results do not depend on thread count or evaluation order.
// The mixing function is SplitMix64's finaliser (Steele, Lea, Flood 2014), a bijection on 64 bits.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string_view>

namespace sasmc {

constexpr std::uint64_t mix64(std::uint64_t z) noexcept {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// FNV-1a of a stream name, then mixed.
constexpr std::uint64_t hash_name(std::string_view s) noexcept {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return mix64(h);
}

// One independent stream: key = f(seed, sample, name); draw(k) = mix(key, k).
class RandomStream {
 public:
  constexpr RandomStream(std::uint64_t seed, std::uint64_t sample, std::string_view name) noexcept
      : key_(mix64(mix64(seed) ^ mix64(sample + 0x632be59bd9b4e019ULL) ^ hash_name(name))) {}

  constexpr std::uint64_t bits(std::uint64_t counter) const noexcept { return mix64(key_ ^ mix64(counter)); }
  // Uniform in [0, 1): the top 53 bits.
  constexpr double uniform(std::uint64_t counter) const noexcept {
    return static_cast<double>(bits(counter) >> 11) * 0x1.0p-53;
  }
  // Standard normal by Box–Muller from draws 2k and 2k+1.
  double normal(std::uint64_t counter) const noexcept {
    const double u1 = 1.0 - uniform(2 * counter);  // (0, 1]
    const double u2 = uniform(2 * counter + 1);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t key_;
};

}  // namespace sasmc
