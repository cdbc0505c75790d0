#include "sagat/common/checksum.h"

#include <cstdio>

namespace sagat {

uint64_t Fnv1a64(std::string_view bytes) {
  uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::string Fnv1a64Hex(std::string_view bytes) {
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(Fnv1a64(bytes)));
  return text;
}

std::string Fnv1a64Text(std::string_view bytes) { return "fnv1a64:" + Fnv1a64Hex(bytes); }

}  // namespace sagat
