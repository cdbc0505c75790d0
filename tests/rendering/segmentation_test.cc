#include "sagat/rendering/segmentation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sagat/common/error.h"
#include "sagat/rendering/renderer.h"
#include "tests/rendering/test_scene.h"

namespace sagat::rendering {
namespace {

// an ellipse drawn with OpenCV into a mask
MaskImage EllipseMask(int w, int h, cv::Point2f centre, cv::Size2f axes, double angle_deg) {
  MaskImage mask(w, h);
  cv::Mat m(h, w, CV_8UC1, mask.data.data());
  cv::ellipse(m, cv::RotatedRect(centre, axes, static_cast<float>(angle_deg)), cv::Scalar(255),
              cv::FILLED);
  return mask;
}

TEST(ActionRegionState, EllipseMoments) {
  const MaskImage mask = EllipseMask(320, 240, {150.0f, 100.0f}, {80.0f, 30.0f}, 30);
  const ActionRegionState state = CalcActionRegionState(mask);
  ASSERT_TRUE(state.visible);
  // OpenCV draws the boundary pixels too: a few per cent more than π a b
  EXPECT_NEAR(state.area_px, M_PI * 40 * 15, 0.05 * M_PI * 40 * 15);
  EXPECT_NEAR(state.area_fraction, state.area_px / (320 * 240), 1e-12);
  EXPECT_NEAR(state.centroid_px.x(), 150, 0.3);
  EXPECT_NEAR(state.centroid_px.y(), 100, 0.3);
  // 30° from +u towards +v (clockwise on screen)
  EXPECT_NEAR(state.orientation_rad, 30 * M_PI / 180, 0.02);
  EXPECT_NEAR(state.major_axis_px, 80, 2);
  EXPECT_NEAR(state.minor_axis_px, 30, 2);
  EXPECT_NEAR(state.bounding_box.x + state.bounding_box.width / 2.0, 150, 1.5);
  EXPECT_GT(state.bounding_box.width, state.bounding_box.height);
}

TEST(ActionRegionState, OrientationRange) {
  for (double angle : {-80.0, -45.0, 0.0, 60.0, 89.0}) {
    const MaskImage mask = EllipseMask(320, 240, {160.0f, 120.0f}, {100.0f, 20.0f}, angle);
    const ActionRegionState state = CalcActionRegionState(mask);
    EXPECT_NEAR(state.orientation_rad, angle * M_PI / 180, 0.02) << angle;
    EXPECT_GT(state.orientation_rad, -M_PI / 2);
    EXPECT_LE(state.orientation_rad, M_PI / 2);
  }
}

TEST(ActionRegionState, RectangleBoundingBox) {
  MaskImage mask(64, 48);
  for (int v = 10; v < 20; ++v) {
    for (int u = 5; u < 35; ++u) mask.at(u, v) = 255;
  }
  const ActionRegionState state = CalcActionRegionState(mask);
  EXPECT_EQ(state.area_px, 300);
  EXPECT_EQ(state.bounding_box.x, 5);
  EXPECT_EQ(state.bounding_box.y, 10);
  EXPECT_EQ(state.bounding_box.width, 30);
  EXPECT_EQ(state.bounding_box.height, 10);
  EXPECT_DOUBLE_EQ(state.centroid_px.x(), 19.5);
  EXPECT_DOUBLE_EQ(state.centroid_px.y(), 14.5);
  EXPECT_NEAR(state.orientation_rad, 0, 1e-12);
}

TEST(ActionRegionState, EmptyMaskIsNotVisibleAndNotAnError) {
  const ActionRegionState state = CalcActionRegionState(MaskImage(320, 240));
  EXPECT_FALSE(state.visible);
  EXPECT_EQ(state.area_px, 0);
  EXPECT_TRUE(std::isnan(state.centroid_px.x()));
  EXPECT_EQ(state.bounding_box.width, 0);
  // below the visibility threshold
  MaskImage tiny(320, 240);
  tiny.at(3, 4) = 255;
  EXPECT_TRUE(CalcActionRegionState(tiny).visible);
  EXPECT_FALSE(CalcActionRegionState(tiny, 5).visible);
  EXPECT_EQ(CalcActionRegionState(tiny, 5).area_px, 1);
  EXPECT_FALSE(CalcActionRegionState(MaskImage{}).visible);
}

TEST(Segmenter, ColorSegmenterAgreesWithLabelSegmenter) {
  Renderer renderer;
  const test::TestScene scene = test::MakeMugScene(&renderer);
  RenderedFrame frame;
  renderer.Render(Camera{}, scene.snapshot, &frame);
  std::unique_ptr<Segmenter> by_label = std::make_unique<LabelSegmenter>();
  std::unique_ptr<Segmenter> by_color =
      std::make_unique<ColorSegmenter>(ColorSegmenter::RangeForColor(test::kCapColor));
  MaskImage label_mask, color_mask;
  by_label->Segment(frame, &label_mask);
  // the colour segmenter sees the colour image only
  RenderedFrame rgb_only;
  rgb_only.rgb = frame.rgb;
  by_color->Segment(rgb_only, &color_mask);
  const ActionRegionState state = CalcActionRegionState(label_mask);
  ASSERT_TRUE(state.visible);
  EXPECT_GT(state.area_px, 200);
  EXPECT_GE(CalcMaskIou(label_mask, color_mask), 0.9);
  EXPECT_EQ(by_label->name(), "label(action_region)");
  EXPECT_THROW(by_label->Segment(rgb_only, &label_mask), InputError);
}

TEST(Segmenter, OccludedActionRegionIsNotVisible) {
  Renderer renderer;
  test::TestScene scene = test::MakeMugScene(&renderer, 0, /*with_mug=*/false);
  // a plate between the camera and the mug's opening, facing the camera
  const Camera camera;
  const Eigen::Vector3d p_cap(0.05, 0.10, 0.0715);
  MeshInstance occluder;
  occluder.mesh = renderer.AddMesh(MakeBoxMesh({0.12, 0.12, 0.005}));
  occluder.label = ToLabel(PartLabel::kGripper);
  occluder.X_WM = camera.X_WC;
  occluder.X_WM.translation() = p_cap + 0.3 * (camera.X_WC.translation() - p_cap);
  RenderedFrame frame;
  MaskImage mask;
  LabelSegmenter segmenter;
  renderer.Render(camera, scene.snapshot, &frame);
  segmenter.Segment(frame, &mask);
  EXPECT_TRUE(CalcActionRegionState(mask).visible);
  scene.snapshot.meshes.push_back(occluder);
  renderer.Render(camera, scene.snapshot, &frame);
  segmenter.Segment(frame, &mask);
  const ActionRegionState state = CalcActionRegionState(mask);
  EXPECT_FALSE(state.visible);
  EXPECT_EQ(state.area_px, 0);
}

TEST(Segmenter, HueRangeWrapsForRed) {
  const HsvRange range = ColorSegmenter::RangeForColor({0.9f, 0.1f, 0.12f});
  EXPECT_GT(range.hue_low, range.hue_high);
  ColorSegmenter segmenter(range);
  RenderedFrame frame;
  frame.rgb.Resize(4, 1);
  const std::uint8_t pixels[4][3] = {{230, 20, 30}, {230, 30, 20}, {20, 230, 30}, {128, 128, 128}};
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) frame.rgb.at(i, 0, c) = pixels[i][c];
  }
  MaskImage mask;
  segmenter.Segment(frame, &mask);
  EXPECT_EQ(mask.data, (std::vector<std::uint8_t>{255, 255, 0, 0}));
  EXPECT_THROW(ColorSegmenter::RangeForColor({0.5f, 0.5f, 0.5f}), InputError);
  HsvRange bad;
  bad.value_low = 300;
  EXPECT_THROW(ColorSegmenter{bad}, InputError);
}

TEST(Segmenter, MaskIou) {
  MaskImage a(4, 1), b(4, 1);
  a.data = {255, 255, 0, 0};
  b.data = {0, 255, 255, 0};
  EXPECT_DOUBLE_EQ(CalcMaskIou(a, b), 1.0 / 3);
  EXPECT_DOUBLE_EQ(CalcMaskIou(MaskImage(3, 3), MaskImage(3, 3)), 1.0);
  EXPECT_THROW(CalcMaskIou(a, MaskImage(2, 2)), InputError);
}

// The gap between a region and the gripper's pixels: between pixel centres, 1 for touching
// pixels, capped at the window, NaN when either is missing.
TEST(Segmenter, GapToTheGripperIsTheDistanceBetweenTheNearestPixels) {
  const Label gripper = ToLabel(PartLabel::kGripper);
  MaskImage mask(200, 100);
  LabelImage labels(200, 100);
  for (int v = 40; v < 50; ++v) {
    for (int u = 10; u < 20; ++u) mask.at(u, v) = 255;
  }
  const ActionRegionState state = CalcActionRegionState(mask);
  // no gripper in the image
  EXPECT_TRUE(std::isnan(CalcGapToLabel(mask, state, labels, gripper)));
  // a gripper column at u = 30: 11 px from the region's last column (u = 19)
  for (int v = 0; v < 100; ++v) labels.at(30, v) = gripper;
  GapScratch scratch;
  EXPECT_FLOAT_EQ(CalcGapToLabel(mask, state, labels, gripper, &scratch), 11);
  // a gripper pixel diagonal to the corner (22, 52) from (19, 49): √(3² + 3²)
  labels.at(22, 52) = gripper;
  EXPECT_NEAR(CalcGapToLabel(mask, state, labels, gripper, &scratch), std::sqrt(18.0), 1e-4);
  // touching
  labels.at(20, 45) = gripper;
  EXPECT_FLOAT_EQ(CalcGapToLabel(mask, state, labels, gripper, &scratch), 1);
  // beyond the window: a gripper only at u = 150 reads as the window
  LabelImage far(200, 100);
  for (int v = 0; v < 100; ++v) far.at(150, v) = gripper;
  EXPECT_EQ(CalcGapToLabel(mask, state, far, gripper), kGapWindowPx);
  // no region
  EXPECT_TRUE(std::isnan(CalcGapToLabel(
      MaskImage(200, 100), CalcActionRegionState(MaskImage(200, 100)), labels, gripper)));
  EXPECT_THROW(CalcGapToLabel(mask, state, LabelImage(20, 10), gripper), InputError);
}

// The depth camera's gap: the nearest pair of back-projected points, so a hand in front of the
// region, which touches it in the image (1 px), is as far as it is in depth.
TEST(Segmenter, DepthGapIsTheDistanceBetweenTheNearestBackProjectedPoints) {
  const Label gripper = ToLabel(PartLabel::kGripper);
  const Camera camera = MakeKinectCamera(200, 100);
  MaskImage mask(200, 100);
  LabelImage labels(200, 100);
  DepthImage depth(200, 100, std::numeric_limits<float>::infinity());
  for (int v = 40; v < 50; ++v) {
    for (int u = 10; u < 20; ++u) {
      mask.at(u, v) = 255;
      depth.at(u, v) = 1.0f;
    }
  }
  const ActionRegionState state = CalcActionRegionState(mask);
  // no gripper in the image
  EXPECT_TRUE(std::isnan(CalcDepthGapToLabel(camera, mask, state, labels, depth, gripper)));
  // the exact nearest pair, by brute force over every pixel
  const auto exact = [&] {
    double best = std::numeric_limits<double>::infinity();
    for (int v = 0; v < 100; ++v) {
      for (int u = 0; u < 200; ++u) {
        if (!mask.at(u, v)) continue;
        const Eigen::Vector3d p = camera.Unproject(Eigen::Vector2d(u, v), depth.at(u, v));
        for (int g = 0; g < 100; ++g) {
          for (int h = 0; h < 200; ++h) {
            if (labels.at(h, g) != gripper) continue;
            best = std::min(best,
                            (camera.Unproject(Eigen::Vector2d(h, g), depth.at(h, g)) - p).norm());
          }
        }
      }
    }
    return best;
  };
  // a gripper block touching the region in the image, 5 cm nearer the camera
  for (int v = 35; v < 55; ++v) {
    for (int u = 20; u < 40; ++u) {
      labels.at(u, v) = gripper;
      depth.at(u, v) = 0.95f;
    }
  }
  DepthGapScratch scratch;
  EXPECT_FLOAT_EQ(CalcGapToLabel(mask, state, labels, gripper), 1);
  const double in_front =
      CalcDepthGapToLabel(camera, mask, state, labels, depth, gripper, &scratch);
  EXPECT_NEAR(in_front, exact(), 1e-6);
  EXPECT_GT(in_front, 0.049);
  // at the region's depth instead: the lateral gap of one pixel, z / f_x
  for (int v = 35; v < 55; ++v) {
    for (int u = 20; u < 40; ++u) depth.at(u, v) = 1.0f;
  }
  EXPECT_NEAR(CalcDepthGapToLabel(camera, mask, state, labels, depth, gripper, &scratch),
              1.0 / camera.fx, 1e-6);
  // beyond the window, and no region
  LabelImage far(200, 100);
  for (int v = 0; v < 100; ++v) far.at(150, v) = gripper;
  EXPECT_EQ(CalcDepthGapToLabel(camera, mask, state, far, depth, gripper), kDepthGapFarM);
  EXPECT_TRUE(std::isnan(CalcDepthGapToLabel(camera, MaskImage(200, 100),
                                             CalcActionRegionState(MaskImage(200, 100)), labels,
                                             depth, gripper)));
  EXPECT_THROW(CalcDepthGapToLabel(camera, mask, state, labels, DepthImage(20, 10), gripper),
               InputError);
}

}  // namespace
}  // namespace sagat::rendering
