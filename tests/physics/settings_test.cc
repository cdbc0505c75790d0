#include "sagat/physics/settings.h"

#include <gtest/gtest.h>

#include "sagat/physics/world.h"

namespace sagat::physics {
namespace {

TEST(BulletGlobals, AreSetBeforeTheFirstWorld) {
  const World world(PhysicsSettings{}, 1);
  const BulletGlobals g = ReadBulletGlobals();
  EXPECT_FLOAT_EQ(g.contact_breaking_threshold, 0.001f);
  EXPECT_FLOAT_EQ(g.broadphase_margin, 0.001f);
  EXPECT_FLOAT_EQ(g.deactivation_time, 0.5f);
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
