#pragma once
/// @file
/// Seeded random streams. All randomness in sagat flows from an explicit seed through these
/// helpers into a std::mt19937_64 passed by pointer; there is no global generator.

#include <cstdint>
#include <random>

namespace sagat {

/// SplitMix64 finaliser: a bijective mix of 64 bits.
constexpr uint64_t MixBits(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// A seed for sub-stream `stream` of `seed` (e.g. one per candidate, one per trial), so that
/// parallel work draws independent numbers whatever the order it runs in.
constexpr uint64_t DeriveSeed(uint64_t seed, uint64_t stream) {
  return MixBits(MixBits(seed) ^ MixBits(stream + 0x632be59bd9b4e019ULL));
}

/// A generator for sub-stream `stream` of `seed`.
inline std::mt19937_64 MakeGenerator(uint64_t seed, uint64_t stream = 0) {
  return std::mt19937_64(DeriveSeed(seed, stream));
}

}  // namespace sagat
