#include "sagat/rendering/renderer.h"

#include <malloc.h>

#include <cmath>
#include <cstdlib>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sagat/common/error.h"
#include "sagat/rendering/segmentation.h"
#include "sagat/rendering/shapes.h"
#include "tests/rendering/test_scene.h"
#include "tests/test_util.h"

namespace sagat::rendering {
namespace {

// A renderer per test binary thread: context creation costs 60–80 ms.
Renderer& SharedRenderer() {
  static Renderer renderer;
  renderer.ClearMeshes();
  return renderer;
}

MeshInstance Instance(MeshId id, const Pose& X_WM, PartLabel part) {
  MeshInstance instance;
  instance.mesh = id;
  instance.X_WM = X_WM;
  instance.label = ToLabel(part);
  return instance;
}

TEST(Renderer, ProcessSettingsInEffect) {
  Renderer& renderer = SharedRenderer();
  (void)renderer;
  const RenderProcessSettings settings = GetRenderProcessSettings();
  EXPECT_TRUE(settings.applied_before_first_context);
  if (!::sagat::test::kSanitizerAllocator) {  // a sanitizer's malloc has no such settings
    EXPECT_TRUE(settings.malloc_trim_threshold_set);
    EXPECT_TRUE(settings.malloc_mmap_threshold_set);
  }
  EXPECT_EQ(settings.opencv_threads, 1);
  // LP_NUM_THREADS: 0 unless the user set it, and then the user's value
  const char* env = std::getenv("LP_NUM_THREADS");
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(settings.lp_num_threads, env);
  if (!settings.lp_num_threads_from_user) {
    EXPECT_STREQ(env, "0");
  }

  // the mallopt values are in effect: an 8 MiB block comes from the heap, not from mmap (the
  // default threshold would be 128 KiB once M_TRIM_THRESHOLD is set), and freeing it does not
  // give the memory back to the kernel
  const struct mallinfo2 before = mallinfo2();
  void* volatile block = std::malloc(8 << 20);
  ASSERT_NE(block, nullptr);
  const struct mallinfo2 during = mallinfo2();
  EXPECT_EQ(during.hblks, before.hblks);
  std::free(block);
  const struct mallinfo2 after = mallinfo2();
  EXPECT_GE(after.arena, during.arena);
}

TEST(Renderer, DescribesAnOpenGl45CoreContext) {
  const std::string description = SharedRenderer().gl_description();
  EXPECT_NE(description.find("4.5"), std::string::npos) << description;
  EXPECT_NE(description.find("Core"), std::string::npos) << description;
}

// the cube's silhouette is the convex hull of its projected corners
TEST(Renderer, CubeLandsWherePinholeModelSays) {
  Renderer& renderer = SharedRenderer();
  const double edge = 0.1;
  const MeshId cube = renderer.AddMesh(MakeBoxMesh(Eigen::Vector3d::Constant(edge)));
  const Camera camera;
  for (const auto& [p, yaw] : {std::pair{Eigen::Vector3d(0.1, 0.0, 0.05), 0.5},
                               std::pair{Eigen::Vector3d(-0.05, 0.2, 0.12), -1.1},
                               std::pair{Eigen::Vector3d(0.3, -0.25, 0.05), 2.0}}) {
    const Pose X_WB = MakePose(
        p, Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d(0.2, 0.1, 1).normalized())));
    SceneSnapshot snapshot;
    snapshot.meshes.push_back(Instance(cube, X_WB, PartLabel::kObject));
    RenderedFrame frame;
    renderer.Render(camera, snapshot, &frame);

    std::vector<cv::Point2f> corners;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d p_B((i & 1 ? 0.5 : -0.5) * edge, (i & 2 ? 0.5 : -0.5) * edge,
                                (i & 4 ? 0.5 : -0.5) * edge);
      const Eigen::Vector2d uv = camera.Project(X_WB * p_B);
      corners.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    }
    std::vector<cv::Point2f> hull;
    cv::convexHull(corners, hull);
    const cv::Moments polygon = cv::moments(hull);
    const double expected_area = polygon.m00;
    const Eigen::Vector2d expected_centroid(polygon.m10 / polygon.m00, polygon.m01 / polygon.m00);

    MaskImage mask;
    LabelSegmenter(ToLabel(PartLabel::kObject)).Segment(frame, &mask);
    const ActionRegionState state = CalcActionRegionState(mask);
    ASSERT_TRUE(state.visible);
    EXPECT_NEAR(state.area_px, expected_area, 0.02 * expected_area) << p.transpose();
    EXPECT_NEAR(state.centroid_px.x(), expected_centroid.x(), 0.5) << p.transpose();
    EXPECT_NEAR(state.centroid_px.y(), expected_centroid.y(), 0.5) << p.transpose();

    // the depth at the centroid pixel is the distance of the cube's surface along z_C
    const int u = static_cast<int>(std::lround(state.centroid_px.x()));
    const int v = static_cast<int>(std::lround(state.centroid_px.y()));
    const double d = frame.depth.at(u, v);
    const Eigen::Vector3d p_surface_W = camera.Unproject(Eigen::Vector2d(u, v), d);
    const Eigen::Vector3d p_surface_B = X_WB.inverse() * p_surface_W;
    EXPECT_NEAR(p_surface_B.cwiseAbs().maxCoeff(), edge / 2, 1e-4) << p_surface_B.transpose();
  }
}

TEST(Renderer, RowsAreTopFirstAndColumnsLeftFirst) {
  Renderer& renderer = SharedRenderer();
  const MeshId cube = renderer.AddMesh(MakeBoxMesh(Eigen::Vector3d::Constant(0.02)));
  Camera camera;
  // a small cube up and to the left of the optical axis lands in the top-left quadrant
  const Eigen::Vector3d p_C(-0.1, -0.08, 0.6);
  SceneSnapshot snapshot;
  snapshot.meshes.push_back(Instance(
      cube, MakePose(camera.X_WC * p_C, Eigen::Quaterniond::Identity()), PartLabel::kObject));
  RenderedFrame frame;
  renderer.Render(camera, snapshot, &frame);
  MaskImage mask;
  LabelSegmenter(ToLabel(PartLabel::kObject)).Segment(frame, &mask);
  const ActionRegionState state = CalcActionRegionState(mask);
  ASSERT_TRUE(state.visible);
  const Eigen::Vector2d expected = camera.Project(camera.X_WC * p_C);
  EXPECT_NEAR(state.centroid_px.x(), expected.x(), 1.0);
  EXPECT_NEAR(state.centroid_px.y(), expected.y(), 1.0);
  EXPECT_LT(expected.x(), camera.cx);
  EXPECT_LT(expected.y(), camera.cy);
}

TEST(Renderer, EveryLabelPixelIsOneOfTheScenesLabels) {
  Renderer& renderer = SharedRenderer();
  const test::TestScene scene = test::MakeMugScene(&renderer);
  RenderedFrame frame;
  renderer.Render(Camera{}, scene.snapshot, &frame);
  const std::set<Label> allowed(scene.labels.begin(), scene.labels.end());
  std::set<Label> seen;
  for (Label label : frame.labels.data) {
    ASSERT_TRUE(allowed.count(label)) << "label " << label;
    seen.insert(label);
  }
  // every part is in view
  EXPECT_EQ(seen, allowed);
  // depth is finite exactly where something was drawn
  for (size_t i = 0; i < frame.labels.data.size(); ++i) {
    const bool drawn = frame.labels.data[i] != ToLabel(PartLabel::kBackground);
    ASSERT_EQ(std::isfinite(frame.depth.data[i]), drawn) << i;
    if (drawn) {
      ASSERT_GT(frame.depth.data[i], 0.4);
      ASSERT_LT(frame.depth.data[i], 2.0);
    }
  }
}

// Leaving colour and depth out changes no label, in either particle mode, and a full render
// afterwards is the same as before (the draw-buffer state does not leak between frames).
TEST(Renderer, LabelsAloneAreTheLabelsOfAFullRender) {
  for (ParticleMode mode : {ParticleMode::kImpostor, ParticleMode::kSphere}) {
    RendererOptions options;
    options.particle_mode = mode;
    Renderer renderer(options);
    const test::TestScene scene = test::MakeMugScene(&renderer, 300, /*with_mug=*/true, 3e-3);
    RenderedFrame full, labels_only, full_again;
    renderer.Render(Camera{}, scene.snapshot, &full);
    renderer.Render(Camera{}, scene.snapshot, &labels_only, {false, false});
    renderer.Render(Camera{}, scene.snapshot, &full_again);
    EXPECT_TRUE(labels_only.rgb.empty());
    EXPECT_TRUE(labels_only.depth.empty());
    EXPECT_EQ(labels_only.labels, full.labels);
    EXPECT_EQ(full_again.rgb, full.rgb);
    EXPECT_EQ(full_again.depth, full.depth);
    RenderedFrame color_only;
    renderer.Render(Camera{}, scene.snapshot, &color_only, {true, false});
    EXPECT_EQ(color_only.rgb, full.rgb);
    EXPECT_EQ(color_only.labels, full.labels);
    EXPECT_TRUE(color_only.depth.empty());
  }
}

TEST(Renderer, LabelOnlyInstanceHidesOnlyInTheLabelImage) {
  Renderer& renderer = SharedRenderer();
  const MeshId cube = renderer.AddMesh(MakeBoxMesh(Eigen::Vector3d::Constant(0.06)));
  const MeshId plate = renderer.AddMesh(MakeBoxMesh({0.5, 0.5, 0.002}));
  const Camera camera;
  SceneSnapshot without;
  without.meshes.push_back(
      Instance(cube, MakePose({0.1, 0, 0.03}, Eigen::Quaterniond::Identity()), PartLabel::kObject));
  SceneSnapshot with = without;
  MeshInstance cap = Instance(plate, MakePose({0.1, 0, 0.1}, Eigen::Quaterniond::Identity()),
                              PartLabel::kActionRegion);
  cap.in_color = false;
  with.meshes.push_back(cap);
  RenderedFrame a, b;
  renderer.Render(camera, without, &a);
  renderer.Render(camera, with, &b);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(a.depth, b.depth);
  // the plate covers the whole cube in the label image
  size_t object = 0, region = 0;
  for (Label label : b.labels.data) {
    object += label == ToLabel(PartLabel::kObject);
    region += label == ToLabel(PartLabel::kActionRegion);
  }
  EXPECT_EQ(object, 0u);
  EXPECT_GT(region, 1000u);
}

TEST(Renderer, ImpostorsCoverWhatSpheresCover) {
  const Camera camera;
  ParticleSet set;
  set.radius = 0.01;
  for (int i = 0; i < 20; ++i) set.positions_W.emplace_back(0.0 + 0.03 * i, 0.01 * i, 0.05);
  SceneSnapshot snapshot;
  snapshot.particles.push_back(set);
  std::vector<MaskImage> masks;
  std::vector<RenderedFrame> frames;
  for (ParticleMode mode : {ParticleMode::kSphere, ParticleMode::kImpostor}) {
    RendererOptions options;
    options.particle_mode = mode;
    options.sphere_subdivisions = 3;  // a round reference
    Renderer renderer(options);
    RenderedFrame frame;
    renderer.Render(camera, snapshot, &frame);
    MaskImage mask;
    LabelSegmenter(ToLabel(PartLabel::kLiquid)).Segment(frame, &mask);
    masks.push_back(mask);
    frames.push_back(frame);
  }
  const ActionRegionState spheres = CalcActionRegionState(masks[0]);
  const ActionRegionState impostors = CalcActionRegionState(masks[1]);
  EXPECT_NEAR(impostors.area_px, spheres.area_px, 0.08 * spheres.area_px);
  EXPECT_GT(CalcMaskIou(masks[0], masks[1]), 0.85);
  EXPECT_NEAR(impostors.centroid_px.x(), spheres.centroid_px.x(), 0.5);
  EXPECT_NEAR(impostors.centroid_px.y(), spheres.centroid_px.y(), 0.5);
  // and their depth agrees inside the discs, off the silhouette where the depth is steep
  // (the sphere surface, within 0.5 mm)
  int compared = 0;
  const int w = masks[0].width;
  auto inside = [&](const MaskImage& m, int u, int v) {
    return m.at(u, v) && m.at(u - 1, v) && m.at(u + 1, v) && m.at(u, v - 1) && m.at(u, v + 1);
  };
  for (int v = 1; v + 1 < masks[0].height; ++v) {
    for (int u = 1; u + 1 < w; ++u) {
      if (inside(masks[0], u, v) && inside(masks[1], u, v)) {
        EXPECT_NEAR(frames[0].depth.at(u, v), frames[1].depth.at(u, v), 5e-4) << u << " " << v;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(Renderer, ParticleCountMayChangeBetweenFrames) {
  Renderer& renderer = SharedRenderer();
  test::TestScene scene = test::MakeMugScene(&renderer, 300, /*with_mug=*/false);
  RenderedFrame frame;
  for (int n : {300, 10, 0, 1000, 300}) {
    scene.snapshot.particles[0].positions_W.resize(
        n, scene.snapshot.particles[0].positions_W.empty()
               ? Eigen::Vector3d(0.15, -0.15, 0.1)
               : scene.snapshot.particles[0].positions_W.back());
    renderer.Render(Camera{}, scene.snapshot, &frame);
    size_t liquid = 0;
    for (Label label : frame.labels.data) liquid += label == ToLabel(PartLabel::kLiquid);
    if (n == 0) {
      EXPECT_EQ(liquid, 0u);
    } else {
      EXPECT_GT(liquid, 0u);
    }
  }
}

TEST(Renderer, TwoThreadsGiveTheImagesOfOneThread) {
  const Camera camera;
  auto render_frames = [&camera](std::vector<RenderedFrame>* frames) {
    Renderer renderer;
    test::TestScene scene = test::MakeMugScene(&renderer, 300, /*with_mug=*/false);
    for (int k = 0; k < 4; ++k) {
      for (auto& p : scene.snapshot.particles[0].positions_W) p.z() -= 0.01;
      scene.snapshot.meshes[1].X_WM.translation().x() += 0.01;
      RenderedFrame frame;
      renderer.Render(camera, scene.snapshot, &frame);
      frames->push_back(frame);
    }
  };
  std::vector<RenderedFrame> serial, a, b;
  render_frames(&serial);
  std::thread ta(render_frames, &a);
  std::thread tb(render_frames, &b);
  ta.join();
  tb.join();
  ASSERT_EQ(serial.size(), 4u);
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  for (size_t k = 0; k < serial.size(); ++k) {
    EXPECT_EQ(a[k].rgb, serial[k].rgb) << k;
    EXPECT_EQ(b[k].rgb, serial[k].rgb) << k;
    EXPECT_EQ(a[k].labels, serial[k].labels) << k;
    EXPECT_EQ(b[k].labels, serial[k].labels) << k;
    EXPECT_EQ(a[k].depth, serial[k].depth) << k;
    EXPECT_EQ(b[k].depth, serial[k].depth) << k;
  }
}

TEST(Renderer, CameraFollowsItsSize) {
  Renderer& renderer = SharedRenderer();
  const test::TestScene scene = test::MakeMugScene(&renderer, 50, /*with_mug=*/false);
  RenderedFrame frame;
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{320, 240}, std::pair{97, 61}}) {
    renderer.Render(MakeKinectCamera(w, h), scene.snapshot, &frame);
    EXPECT_EQ(frame.rgb.width, w);
    EXPECT_EQ(frame.labels.height, h);
    EXPECT_EQ(frame.rgb.data.size(), static_cast<size_t>(w * h * 3));
  }
}

TEST(Renderer, RejectsCameraInsideAMesh) {
  Renderer& renderer = SharedRenderer();
  const MeshId cube = renderer.AddMesh(MakeBoxMesh(Eigen::Vector3d::Constant(0.1)));
  SceneSnapshot snapshot;
  Camera camera;
  snapshot.meshes.push_back(
      Instance(cube,
               MakePose(camera.X_WC.translation() + Eigen::Vector3d(0.02, -0.03, 0.01),
                        Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()))),
               PartLabel::kGripper));
  RenderedFrame frame;
  try {
    renderer.Render(camera, snapshot, &frame);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera: field 'pose': origin"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("inside the bounding box of mesh instance 0 (label "
                                         "gripper)"),
              std::string::npos)
        << e.what();
  }
  // moved away, it renders
  snapshot.meshes[0].X_WM.translation() = Eigen::Vector3d(0.1, 0, 0.05);
  EXPECT_NO_THROW(renderer.Render(camera, snapshot, &frame));
}

TEST(Renderer, RejectsBadInput) {
  Renderer& renderer = SharedRenderer();
  RenderedFrame frame;
  SceneSnapshot snapshot;
  Camera camera;
  camera.fx = 0;
  EXPECT_THROW(
      {
        try {
          renderer.Render(camera, snapshot, &frame);
        } catch (const InputError& e) {
          EXPECT_STREQ(e.what(), "camera: field 'fx': 0 must be a positive focal length");
          throw;
        }
      },
      InputError);
  // an unknown mesh
  snapshot.meshes.push_back(Instance(MeshId{3}, Pose::Identity(), PartLabel::kObject));
  try {
    renderer.Render(Camera{}, snapshot, &frame);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("MeshId 3 is not one of the 0 uploaded meshes"),
              std::string::npos)
        << e.what();
  }
  // a bad particle radius
  snapshot.meshes.clear();
  snapshot.particles.emplace_back();
  snapshot.particles[0].radius = -1;
  EXPECT_THROW(renderer.Render(Camera{}, snapshot, &frame), InputError);
  // an empty mesh, an index out of range
  EXPECT_THROW(renderer.AddMesh(TriangleMesh{}), InputError);
  TriangleMesh broken = MakeBoxMesh(Eigen::Vector3d::Ones());
  broken.triangles[0][1] = 99;
  try {
    renderer.AddMesh(broken);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("index 99 is out of range [0, 8)"), std::string::npos);
  }
  // options
  RendererOptions options;
  options.ambient = 2;
  EXPECT_THROW(Renderer{options}, InputError);
}

TEST(Renderer, ClearMeshesInvalidatesIds) {
  Renderer& renderer = SharedRenderer();
  const MeshId id = renderer.AddMesh(MakeBoxMesh(Eigen::Vector3d::Ones()));
  EXPECT_EQ(renderer.num_meshes(), 1);
  renderer.ClearMeshes();
  EXPECT_EQ(renderer.num_meshes(), 0);
  EXPECT_THROW(renderer.mesh_bounds(id), InputError);
}

}  // namespace
}  // namespace sagat::rendering
