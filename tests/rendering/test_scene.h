#pragma once
// The test scene shared by the rendering tests and the benchmark: the libmujoco-samples mug on
// the table, its opening marked by a green cap, the pour target and liquid particles. It
// mirrors tests/data/rendering/mug_scene.yaml.

#include <string>
#include <vector>

#include "sagat/common/mesh.h"
#include "sagat/common/pose.h"
#include "sagat/rendering/renderer.h"
#include "sagat/rendering/shapes.h"

namespace sagat::rendering::test {

inline constexpr const char* kMugPath = "/usr/share/mujoco/model/mug/mug.obj";

// the cap's colour: a saturated green no other part of the scene has
inline const Eigen::Vector3f kCapColor{0.1f, 0.8f, 0.25f};

struct TestScene {
  SceneSnapshot snapshot;
  std::vector<Label> labels;  // every label the scene uses, background included
};

// Uploads the meshes and builds the snapshot; `num_particles` particles in a loose column
// above the target; `with_mug` false replaces the 24.5k-triangle mug by a cylinder;
// `mug_cell` > 0 draws the mug simplified by vertex clustering (3 mm: 9.0k triangles).
inline TestScene MakeMugScene(Renderer* renderer, int num_particles = 300, bool with_mug = true,
                              double mug_cell = 0) {
  TestScene scene;
  const auto add = [&](const TriangleMesh& mesh, const Pose& X_WM, PartLabel part,
                       const Eigen::Vector3f& color) {
    MeshInstance instance;
    instance.mesh = renderer->AddMesh(mesh);
    instance.X_WM = X_WM;
    instance.label = ToLabel(part);
    instance.color = color;
    scene.snapshot.meshes.push_back(instance);
  };
  const Eigen::Vector3d p_mug(0.05, 0.10, 0.0);
  // table top at z = 0
  add(MakeBoxMesh({1.2, 0.8, 0.04}), MakePose({0.1, 0, -0.02}, Eigen::Quaterniond::Identity()),
      PartLabel::kTable, {0.55f, 0.40f, 0.25f});
  // the mug: centimetres, y up -> metres, z up
  if (with_mug) {
    const TriangleMesh mug = LoadMesh(kMugPath, 0.01);
    add(mug_cell > 0 ? SimplifyByVertexClustering(mug, mug_cell) : mug,
        MakePose(p_mug, QuaternionFromXyzw(M_SQRT1_2, 0, 0, M_SQRT1_2)), PartLabel::kObject,
        {0.85f, 0.85f, 0.80f});
  } else {
    add(MakeCylinderMesh(0.0447, 0.072),
        MakePose(p_mug + Eigen::Vector3d(0, 0, 0.036), Eigen::Quaterniond::Identity()),
        PartLabel::kObject, {0.85f, 0.85f, 0.80f});
  }
  // the opening: a thin disc just below the rim
  add(MakeCylinderMesh(0.041, 0.002),
      MakePose(p_mug + Eigen::Vector3d(0, 0, 0.0715), Eigen::Quaterniond::Identity()),
      PartLabel::kActionRegion, kCapColor);
  // the pour target
  add(MakeCylinderMesh(0.05, 0.08), MakePose({0.15, -0.15, 0.04}, Eigen::Quaterniond::Identity()),
      PartLabel::kTarget, {0.9f, 0.55f, 0.15f});
  // liquid: a loose column between mug and target
  ParticleSet liquid;
  liquid.radius = 0.005;
  for (int i = 0; i < num_particles; ++i) {
    const double a = 2.39996 * i;  // golden angle
    const double r = 0.025 * std::sqrt((i % 50) / 50.0);
    liquid.positions_W.emplace_back(0.15 + r * std::cos(a), -0.15 + r * std::sin(a),
                                    0.09 + 0.004 * (i / 10));
  }
  scene.snapshot.particles.push_back(liquid);
  scene.labels = {ToLabel(PartLabel::kBackground), ToLabel(PartLabel::kTable),
                  ToLabel(PartLabel::kObject),     ToLabel(PartLabel::kActionRegion),
                  ToLabel(PartLabel::kTarget),     ToLabel(PartLabel::kLiquid)};
  return scene;
}

}  // namespace sagat::rendering::test
