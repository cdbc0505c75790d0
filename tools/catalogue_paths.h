#pragma once
// Where the shipped scenarios live: $SAGAT_SCENARIOS_DIR, else the source tree's scenarios/
// folder (compiled in as SAGAT_SCENARIOS_DIR).
#include <cstdlib>
#include <string>

namespace sagat::tools {

inline std::string ScenariosDir() {
  if (const char* env = std::getenv("SAGAT_SCENARIOS_DIR"); env != nullptr && *env != '\0')
    return env;
#ifdef SAGAT_SCENARIOS_DIR
  return SAGAT_SCENARIOS_DIR;
#else
  return "scenarios";
#endif
}

}  // namespace sagat::tools
