#include "sagat/physics/settings.h"

#include <gtest/gtest.h>

#include "sagat/physics/world.h"

namespace sagat::physics {
namespace {

TEST(BulletGlobals, AreSetBeforeTheFirstWorld) {
  const World world(PhysicsSettings{}, 1);
  EXPECT_FLOAT_EQ(ReadBulletGlobals().deactivation_time, 0.5f);
}

TEST(PhysicsSettings, RejectsOutOfRangeValues) {
  PhysicsSettings s;
  std::string error;
  EXPECT_TRUE(s.IsValid(&error));
  s.time_step = 0.1;
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_NE(error.find("time_step"), std::string::npos);
}

}  // namespace
}  // namespace sagat::physics
