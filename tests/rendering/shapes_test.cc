#include "sagat/rendering/shapes.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/rendering/renderer.h"
#include "sagat/rendering/segmentation.h"
#include "tests/rendering/test_scene.h"

namespace sagat::rendering {
namespace {

TEST(Shapes, ClosedAndSized) {
  const TriangleMesh box = MakeBoxMesh({0.1, 0.2, 0.3});
  EXPECT_TRUE(IsWatertight(box));
  EXPECT_NEAR(CalcMassProperties(box).volume, 0.006, 1e-12);
  const TriangleMesh cylinder = MakeCylinderMesh(0.05, 0.1, 64);
  EXPECT_TRUE(IsWatertight(cylinder));
  EXPECT_NEAR(CalcMassProperties(cylinder).volume, M_PI * 0.0025 * 0.1,
              0.005 * M_PI * 0.0025 * 0.1);
  const TriangleMesh sphere = MakeSphereMesh(0.5, 1);
  EXPECT_EQ(sphere.triangles.size(), 80u);
  EXPECT_TRUE(IsWatertight(sphere));
  EXPECT_GT(CalcMassProperties(sphere).volume, 0);
  EXPECT_THROW(MakeBoxMesh({0.1, 0, 0.1}), InputError);
  EXPECT_THROW(MakeCylinderMesh(0.1, 0.1, 2), InputError);
}

TEST(Shapes, VertexClusteringKeepsTheSilhouette) {
  const TriangleMesh mug = LoadMesh(test::kMugPath, 0.01);
  const TriangleMesh coarse = SimplifyByVertexClustering(mug, 0.003);
  // 24.5k -> about 9k triangles (the benchmark's 10k-triangle mug)
  EXPECT_LT(coarse.triangles.size(), 10000u);
  EXPECT_GT(coarse.triangles.size(), 8000u);
  EXPECT_LT((coarse.CalcBounds().min() - mug.CalcBounds().min()).norm(), 0.003);
  EXPECT_LT((coarse.CalcBounds().max() - mug.CalcBounds().max()).norm(), 0.003);
  // a small cell leaves a coarse mesh alone
  const TriangleMesh box = MakeBoxMesh({0.1, 0.1, 0.1});
  EXPECT_EQ(SimplifyByVertexClustering(box, 1e-4).triangles.size(), 12u);
  EXPECT_THROW(SimplifyByVertexClustering(box, 0), InputError);

  // drawn by the default camera, the two mugs cover the same pixels, all but a few
  Renderer renderer;
  const Pose X_WM = MakePose({0.05, 0.1, 0}, QuaternionFromXyzw(M_SQRT1_2, 0, 0, M_SQRT1_2));
  std::vector<MaskImage> masks;
  for (const TriangleMesh* mesh : {&mug, &coarse}) {
    SceneSnapshot snapshot;
    MeshInstance instance;
    instance.mesh = renderer.AddMesh(*mesh);
    instance.X_WM = X_WM;
    snapshot.meshes.push_back(instance);
    RenderedFrame frame;
    renderer.Render(Camera{}, snapshot, &frame);
    masks.emplace_back();
    LabelSegmenter(ToLabel(PartLabel::kObject)).Segment(frame, &masks.back());
  }
  const double iou = CalcMaskIou(masks[0], masks[1]);
  EXPECT_GT(iou, 0.95);
  std::printf("IoU of the mug masks: %.4f\n", iou);
}

}  // namespace
}  // namespace sagat::rendering
