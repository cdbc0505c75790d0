#pragma once
/// @file
/// A fast non-cryptographic checksum (64-bit FNV-1a) for detecting torn or edited records and
/// for provenance (which demonstration file a policy was fitted to). Not a defence against
/// deliberate tampering. The one FNV-1a of sagat; the library's SHA-256 is
/// assessment/internal/sha256.h.

#include <cstdint>
#include <string>
#include <string_view>

namespace sagat {

/// 64-bit FNV-1a of the bytes.
uint64_t Fnv1a64(std::string_view bytes);

/// Fnv1a64 as 16 lower-case hex digits.
std::string Fnv1a64Hex(std::string_view bytes);

/// Fnv1a64Hex with its algorithm named, "fnv1a64:<16 hex digits>": how a policy's demo
/// provenance spells it.
std::string Fnv1a64Text(std::string_view bytes);

}  // namespace sagat
