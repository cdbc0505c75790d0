// The real kitchenware meshes of scenarios/objects/real (fetched by tools/fetch_meshes.sh, no
// one here drew them): each loads without a hand edit, stands on its base and holds water.
#include <filesystem>

#include <gtest/gtest.h>

#include "sagat/scenarios/catalogue.h"
#include "sagat/scenarios/object.h"
#include "tests/scenarios/hold_liquid.h"

namespace sagat::scenarios {
namespace {

const std::string kReal = std::string(SAGAT_SOURCE_DIR) + "/scenarios/objects/real";

std::vector<std::string> RealObjectFiles() { return ListObjectFiles(kReal); }

class RealMesh : public ::testing::TestWithParam<std::string> {};

TEST_P(RealMesh, StandsOnItsBaseAndHoldsWaterFor10Seconds) {
  const auto model = LoadObject(GetParam());
  const Eigen::AlignedBox3d b = model->geometry.solid.CalcBounds();
  EXPECT_NEAR(b.min().z(), 0, 1e-6);
  EXPECT_GT(model->geometry.cavity.CalcVolume(), 20e-6) << "a container of 20 ml at least";
  EXPECT_GT(model->mass.mass, 0.02);
  test::ExpectHoldsLiquidAtRestFor10Seconds(*model);
}

INSTANTIATE_TEST_SUITE_P(Fetched, RealMesh, ::testing::ValuesIn(RealObjectFiles()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           return std::filesystem::path(p.param).stem().string();
                         });

TEST(RealMesh, AtLeastTenShip) { EXPECT_GE(RealObjectFiles().size(), 10u); }

}  // namespace
}  // namespace sagat::scenarios
