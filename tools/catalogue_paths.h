#pragma once
// Where the shipped scenarios live: scenarios::ScenariosDir() ($SAGAT_SCENARIOS_DIR, else the
// source tree's scenarios/ folder).
#include "sagat/scenarios/catalogue.h"

namespace sagat::tools {

using scenarios::ScenariosDir;

}  // namespace sagat::tools
