// One 320 × 240 camera frame as the rollout renders it: colour + labels + depth, readback, the
// label segmenter and the action-region state; the libmujoco-samples mug (24.5k triangles, or
// 9.0k after vertex clustering),
// table, cap, target and 300 liquid particles drawn as impostors or as 80-triangle spheres.
#include <algorithm>

#include <benchmark/benchmark.h>

#include "sagat/rendering/renderer.h"
#include "sagat/rendering/segmentation.h"
#include "tests/rendering/test_scene.h"

namespace sagat::rendering {
namespace {

// `labels_only`: render only what the segmenter reads, as a rollout without pictures does;
// `without_table`: drop the table (the first mesh), to see what the static background costs
void RunFrames(benchmark::State& state, ParticleMode mode, int num_particles, bool with_mug,
               bool color_segmenter, double mug_cell = 0, bool labels_only = false,
               bool without_table = false, bool with_depth = false) {
  RendererOptions options;
  options.particle_mode = mode;
  Renderer renderer(options);
  test::TestScene scene = test::MakeMugScene(&renderer, num_particles, with_mug, mug_cell);
  if (without_table) scene.snapshot.meshes.erase(scene.snapshot.meshes.begin());
  const Camera camera;
  RenderedFrame frame;
  MaskImage mask;
  std::unique_ptr<Segmenter> segmenter;
  if (color_segmenter) {
    segmenter = std::make_unique<ColorSegmenter>(ColorSegmenter::RangeForColor(test::kCapColor));
  } else {
    segmenter = std::make_unique<LabelSegmenter>();
  }
  // the particles fall a little every frame, as in a rollout
  std::vector<Eigen::Vector3d>* positions =
      scene.snapshot.particles.empty() ? nullptr : &scene.snapshot.particles[0].positions_W;
  int k = 0;
  double visible = 0;
  for (auto _ : state) {
    if (positions != nullptr) {
      for (auto& p : *positions) p.z() += (k % 2 ? 1e-3 : -1e-3);
    }
    ++k;
    RenderTargets targets = labels_only ? segmenter->targets() : RenderTargets{};
    targets.depth = targets.depth || with_depth;
    renderer.Render(camera, scene.snapshot, &frame, targets);
    segmenter->Segment(frame, &mask);
    const ActionRegionState region = CalcActionRegionState(mask);
    visible += region.visible;
    benchmark::DoNotOptimize(region);
  }
  state.counters["visible"] = benchmark::Counter(visible, benchmark::Counter::kAvgIterations);
}

void BM_FrameMugImpostors(benchmark::State& state) {
  RunFrames(state, ParticleMode::kImpostor, 300, true, false);
}
void BM_FrameMugSpheres(benchmark::State& state) {
  RunFrames(state, ParticleMode::kSphere, 300, true, false);
}
// the mug simplified to 9.0k triangles by 3 mm vertex clustering (mask IoU 0.99 with the full one)
void BM_FrameMug9kImpostors(benchmark::State& state) {
  RunFrames(state, ParticleMode::kImpostor, 300, true, false, 0.003);
}
void BM_FrameMug9kSpheres(benchmark::State& state) {
  RunFrames(state, ParticleMode::kSphere, 300, true, false, 0.003);
}
void BM_FrameMugNoParticles(benchmark::State& state) {
  RunFrames(state, ParticleMode::kImpostor, 0, true, false);
}
void BM_FrameCylinderImpostors(benchmark::State& state) {
  RunFrames(state, ParticleMode::kImpostor, 300, false, false);
}
// what a rollout without pictures renders: the labels only
void BM_FrameMug9kImpostorsLabelsOnly(benchmark::State& state) {
  RunFrames(state, ParticleMode::kImpostor, 300, true, false, 0.003, true);
}
// what a rollout scored with the depth camera's gap renders: the labels and the depth
void BM_FrameMug9kImpostorsLabelsAndDepth(benchmark::State& state) {
  RunFrames(state, ParticleMode::kImpostor, 300, true, false, 0.003, true, false, true);
}
void BM_FrameCylinderImpostorsLabelsOnly(benchmark::State& state) {
  RunFrames(state, ParticleMode::kImpostor, 300, false, false, 0, true);
}
void BM_FrameCylinderImpostorsLabelsOnlyNoTable(benchmark::State& state) {
  RunFrames(state, ParticleMode::kImpostor, 300, false, false, 0, true, true);
}
void BM_FrameMugImpostorsColorSegmenter(benchmark::State& state) {
  RunFrames(state, ParticleMode::kImpostor, 300, true, true);
}

void BM_EmptyFrame(benchmark::State& state) {
  Renderer renderer;
  RenderedFrame frame;
  for (auto _ : state) renderer.Render(Camera{}, SceneSnapshot{}, &frame);
}

// One rendered frame of the mug scene and its action-region mask.
struct SegmentedMug {
  Renderer renderer;
  RenderedFrame frame;
  LabelSegmenter segmenter;
  MaskImage mask;
  SegmentedMug() {
    const test::TestScene scene = test::MakeMugScene(&renderer, 300, false);
    renderer.Render(Camera{}, scene.snapshot, &frame);
    segmenter.Segment(frame, &mask);
  }
};

void BM_ActionRegionState(benchmark::State& state) {
  SegmentedMug mug;
  for (auto _ : state) {
    mug.segmenter.Segment(mug.frame, &mug.mask);
    benchmark::DoNotOptimize(CalcActionRegionState(mug.mask));
  }
}

// the image gap between the region and a gripper block 10 px right of it (CameraView's per-frame
// addition to the state)
void BM_GapToGripper(benchmark::State& state) {
  SegmentedMug mug;
  const ActionRegionState region = CalcActionRegionState(mug.mask);
  LabelImage& labels = mug.frame.labels;
  const PixelBox& b = region.bounding_box;
  const Label gripper = ToLabel(PartLabel::kGripper);
  for (int v = b.y; v < std::min(labels.height, b.y + 40); ++v) {
    for (int u = b.x + b.width + 10; u < std::min(labels.width, b.x + b.width + 30); ++u)
      labels.at(u, v) = gripper;
  }
  GapScratch scratch;
  for (auto _ : state) {
    benchmark::DoNotOptimize(CalcGapToLabel(mug.mask, region, labels, gripper, &scratch));
  }
  state.counters["gap_px"] = CalcGapToLabel(mug.mask, region, labels, gripper, &scratch);
}

// the 3-D gap between the region and that block, 2 cm nearer the camera than the region
void BM_DepthGapToGripper(benchmark::State& state) {
  SegmentedMug mug;
  const ActionRegionState region = CalcActionRegionState(mug.mask);
  LabelImage& labels = mug.frame.labels;
  DepthImage& depth = mug.frame.depth;
  const PixelBox& b = region.bounding_box;
  const Label gripper = ToLabel(PartLabel::kGripper);
  const float z =
      depth.at(static_cast<int>(region.centroid_px.x()), static_cast<int>(region.centroid_px.y())) -
      0.02f;
  for (int v = b.y; v < std::min(labels.height, b.y + 40); ++v) {
    for (int u = b.x + b.width + 10; u < std::min(labels.width, b.x + b.width + 30); ++u) {
      labels.at(u, v) = gripper;
      depth.at(u, v) = z;
    }
  }
  const Camera camera;
  DepthGapScratch scratch;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        CalcDepthGapToLabel(camera, mug.mask, region, labels, depth, gripper, &scratch));
  }
  state.counters["gap_mm"] =
      1e3 * CalcDepthGapToLabel(camera, mug.mask, region, labels, depth, gripper, &scratch);
}

BENCHMARK(BM_FrameMugImpostors)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameMugSpheres)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameMug9kImpostors)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameMug9kSpheres)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameMugNoParticles)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameCylinderImpostors)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameMug9kImpostorsLabelsOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameMug9kImpostorsLabelsAndDepth)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameCylinderImpostorsLabelsOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameCylinderImpostorsLabelsOnlyNoTable)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameMugImpostorsColorSegmenter)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EmptyFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ActionRegionState)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GapToGripper)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DepthGapToGripper)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace sagat::rendering

BENCHMARK_MAIN();
