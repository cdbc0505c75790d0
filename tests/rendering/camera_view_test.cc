#include "sagat/rendering/camera_view.h"

#include <gtest/gtest.h>

#include "tests/rendering/test_scene.h"

namespace sagat::rendering {
namespace {

TEST(CameraView, ObserveRendersSegmentsAndMeasures) {
  CameraView view;
  test::TestScene scene = test::MakeMugScene(&view.renderer(), 50, /*with_mug=*/false);
  const Camera camera;
  const ActionRegionState& state = view.Observe(camera, scene.snapshot);
  EXPECT_TRUE(state.visible);
  EXPECT_EQ(view.frame().rgb.width, camera.width);
  EXPECT_EQ(view.mask().width, camera.width);
  // the same as doing it by hand
  MaskImage mask;
  LabelSegmenter().Segment(view.frame(), &mask);
  EXPECT_EQ(mask, view.mask());
  EXPECT_EQ(CalcActionRegionState(mask).area_px, state.area_px);
  // the cap's centroid is near the projection of its centre
  const Eigen::Vector2d expected = camera.Project({0.05, 0.10, 0.0725});
  EXPECT_NEAR(state.centroid_px.x(), expected.x(), 1.0);
  EXPECT_NEAR(state.centroid_px.y(), expected.y(), 1.0);
  // the cap under the table top: the table hides it
  scene.snapshot.meshes[2].X_WM.translation().z() = -0.5;
  EXPECT_FALSE(view.Observe(camera, scene.snapshot).visible);
}

TEST(CameraView, TakesAnotherSegmenter) {
  CameraView view({},
                  std::make_unique<ColorSegmenter>(ColorSegmenter::RangeForColor(test::kCapColor)));
  const test::TestScene scene = test::MakeMugScene(&view.renderer(), 0, /*with_mug=*/false);
  EXPECT_TRUE(view.Observe(Camera{}, scene.snapshot).visible);
  EXPECT_EQ(view.segmenter().name().substr(0, 5), "color");
}

}  // namespace
}  // namespace sagat::rendering
