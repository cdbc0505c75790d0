#pragma once
/// @file
/// A fast non-cryptographic checksum (64-bit FNV-1a) for detecting torn or edited records.
/// Not a defence against deliberate tampering.

#include <cstdint>
#include <string>
#include <string_view>

namespace sagat {

/// 64-bit FNV-1a of the bytes.
uint64_t Fnv1a64(std::string_view bytes);

/// Fnv1a64 as 16 lower-case hex digits.
std::string Fnv1a64Hex(std::string_view bytes);

}  // namespace sagat
