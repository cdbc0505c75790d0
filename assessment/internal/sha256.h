#pragma once
// SHA-256 of a byte string (OpenSSL's EVP interface), for library checksums.

#include <string>

namespace sagat::assessment::internal {

// The digest as 64 lowercase hex digits. Aborts (SAGAT_DEMAND) if OpenSSL fails, which only
// happens without memory.
std::string Sha256Hex(const std::string& bytes);

// "sha256:" and Sha256Hex: how a library's checksum and a batch plan's input hash spell it.
std::string Sha256Text(const std::string& bytes);

}  // namespace sagat::assessment::internal
