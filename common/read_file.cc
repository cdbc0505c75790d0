#include "sagat/common/read_file.h"

#include <fstream>
#include <sstream>

#include "sagat/common/error.h"

namespace sagat {

std::string ReadWholeFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowInputError(path, "", "cannot open " + what);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) ThrowInputError(path, "", "cannot read " + what);
  return bytes.str();
}

}  // namespace sagat
