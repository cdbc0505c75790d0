#pragma once
// A content checksum for provenance (not for security): 64-bit FNV-1a.

#include <cstdint>
#include <cstdio>
#include <string>

namespace sagat::dmp::internal {

inline uint64_t Fnv1a64(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

// "fnv1a64:<16 lowercase hex digits>".
inline std::string ChecksumText(const std::string& bytes) {
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(Fnv1a64(bytes)));
  return std::string("fnv1a64:") + hex;
}

}  // namespace sagat::dmp::internal
