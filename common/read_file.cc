#include "sagat/common/read_file.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sagat/common/error.h"

namespace sagat {

std::string ReadWholeFile(const std::string& path, const std::string& what) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error && error != std::errc::no_such_file_or_directory) {
    ThrowInputError(path.size() > 256 ? path.substr(0, 256) + "..." : path, "",
                    "cannot open " + what + ": " + error.message());
  }
  if (!std::filesystem::exists(status)) ThrowInputError(path, "", "no such " + what);
  // a directory, a device (/dev/zero), a pipe: refused before reading, which may never end
  if (!std::filesystem::is_regular_file(status)) {
    ThrowInputError(path, "", "the " + what + " is not a regular file");
  }
  const auto size = std::filesystem::file_size(path, error);
  if (!error && size > kMaxInputFileBytes) {
    ThrowInputError(path, "",
                    "the " + what + " has " + std::to_string(size) + " bytes, over the limit of " +
                        std::to_string(kMaxInputFileBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowInputError(path, "", "cannot open " + what);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) ThrowInputError(path, "", "cannot read " + what);
  return bytes.str();
}

size_t FindInvalidUtf8(const std::string& text) {
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  for (size_t i = 0; i < n;) {
    const unsigned char c = b[i];
    size_t length = 0;
    uint32_t code = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      length = 2, code = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      length = 3, code = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      length = 4, code = c & 0x07;
    } else {
      return i;
    }
    if (i + length > n) return i;
    for (size_t k = 1; k < length; ++k) {
      if ((b[i + k] & 0xC0) != 0x80) return i;
      code = (code << 6) | (b[i + k] & 0x3F);
    }
    // overlong forms, surrogates and code points past U+10FFFF are not UTF-8
    const uint32_t least[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < least[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return i;
    i += length;
  }
  return std::string::npos;
}

std::string ReadTextFile(const std::string& path, const std::string& what) {
  std::string text = ReadWholeFile(path, what);
  const size_t bad = FindInvalidUtf8(text);
  if (bad != std::string::npos) {
    const size_t line = 1 + static_cast<size_t>(std::count(text.begin(), text.begin() + bad, '\n'));
    ThrowInputError(path, "line " + std::to_string(line),
                    "the " + what + " is not UTF-8 text (byte " + std::to_string(bad) + ")");
  }
  return text;
}

}  // namespace sagat
