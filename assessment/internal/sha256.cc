#include "sagat/assessment/internal/sha256.h"

#include <cstdio>
#include <memory>

#include <openssl/evp.h>

#include "sagat/common/error.h"

namespace sagat::assessment::internal {

std::string Sha256Hex(const std::string& bytes) {
  // one RAII context; every return code checked here
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
  SAGAT_DEMAND(ctx != nullptr);
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  SAGAT_DEMAND(EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) == 1);
  SAGAT_DEMAND(EVP_DigestUpdate(ctx.get(), bytes.data(), bytes.size()) == 1);
  SAGAT_DEMAND(EVP_DigestFinal_ex(ctx.get(), digest, &size) == 1);
  SAGAT_DEMAND(size == 32);
  std::string hex(64, '0');
  static const char kDigits[] = "0123456789abcdef";
  for (unsigned int i = 0; i < size; ++i) {
    hex[2 * i] = kDigits[digest[i] >> 4];
    hex[2 * i + 1] = kDigits[digest[i] & 15];
  }
  return hex;
}

std::string Sha256Text(const std::string& bytes) { return "sha256:" + Sha256Hex(bytes); }

}  // namespace sagat::assessment::internal
