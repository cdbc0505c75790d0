// `sagat show`: a picture of an object on the table with its parts coloured, the task's G*
// box and grasp candidates as small gripper glyphs (those inside G* highlighted); with --arm,
// the arm at the inverse-kinematics solution for a hand pose.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sagat/assessment/scoring.h"
#include "sagat/common/error.h"
#include "sagat/common/pose.h"
#include "sagat/kinematics/arm_file.h"
#include "sagat/kinematics/reach.h"
#include "sagat/plot/plot.h"
#include "sagat/rendering/camera.h"
#include "sagat/rendering/media.h"
#include "sagat/rendering/renderer.h"
#include "sagat/rendering/shapes.h"
#include "sagat/scenarios/candidates.h"
#include "sagat/scenarios/catalogue.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/task.h"
#include "sagat/tools/catalogue_paths.h"
#include "sagat/tools/command.h"
#include "sagat/tools/detector_options.h"
#include "sagat/tools/option_checks.h"
#include "sagat/tools/output_paths.h"

namespace sagat::tools {
namespace {

struct ShowArgs {
  std::string object, task = "pour", candidates, out;
  std::string results;               // a results file of sagat score or batch
  std::string color_by = "success";  // with --results: success or confidence
  DetectorArgs detector;             // how --candidates is read
  std::string arm, arm_pose;         // an arm file, and the hand pose X_WE to draw it at
  int max_draw = 60;
  int width = 480, height = 360;
};

constexpr double kPi = 3.14159265358979323846;

// Colours of scored candidates: by the ground truth (success, failure, not simulated) or by C
// on a viridis scale from 0 to the largest C, with the legend that says so.
struct ResultColors {
  ResultColors(const std::vector<assessment::ScoredCandidate>& results, bool confidence)
      : by_confidence(confidence) {
    for (const auto& r : results) max_confidence = std::max(max_confidence, r.confidence);
  }
  static Eigen::Vector3f Viridis(double x) { return plot::ViridisColor(x).cast<float>() / 255.0f; }
  static Eigen::Matrix<std::uint8_t, 3, 1> Bytes(const Eigen::Vector3f& c) {
    return (255.0f * c).array().round().cast<std::uint8_t>();
  }
  Eigen::Vector3f Of(const assessment::ScoredCandidate& r) const {
    if (by_confidence) return Viridis(max_confidence > 0 ? r.confidence / max_confidence : 0);
    if (scenarios::IsFailure(r.status) || r.status == scenarios::RolloutStatus::kUnreachable)
      return kNotSimulated;
    return r.success ? kSuccess : kFailure;
  }
  std::vector<rendering::LegendEntry> Legend() const {
    if (!by_confidence)
      return {{"success", Bytes(kSuccess)},
              {"failure", Bytes(kFailure)},
              {"not simulated", Bytes(kNotSimulated)}};
    std::vector<rendering::LegendEntry> legend;
    for (const double x : {1.0, 0.5, 0.0}) {
      char label[32];
      std::snprintf(label, sizeof(label), "C = %.3g", x * max_confidence);
      legend.push_back({label, Bytes(Viridis(x))});
    }
    return legend;
  }
  inline static const Eigen::Vector3f kSuccess{0.1f, 0.75f, 0.25f};
  inline static const Eigen::Vector3f kFailure{0.9f, 0.15f, 0.15f};
  inline static const Eigen::Vector3f kNotSimulated{0.55f, 0.55f, 0.6f};
  bool by_confidence = false;
  double max_confidence = 0;
};

// G*'s wire box, and the candidates drawn without results
const Eigen::Vector3f kGStarColor{0.1f, 0.9f, 0.2f};
const Eigen::Vector3f kInsideColor{0.2f, 1.0f, 0.3f};
const Eigen::Vector3f kOutsideColor{0.55f, 0.55f, 0.6f};
const Eigen::Vector3f kBaselineColor{1.0f, 0.1f, 0.1f};

// part colours, in the order of the object's parts; the body keeps the object's colour
const Eigen::Vector3f kPartColors[] = {{0.95f, 0.55f, 0.1f}, {0.85f, 0.2f, 0.6f},
                                       {0.2f, 0.7f, 0.85f},  {0.2f, 0.75f, 0.3f},
                                       {0.9f, 0.85f, 0.2f},  {0.55f, 0.35f, 0.85f}};

rendering::MeshInstance Instance(rendering::Renderer* r, const TriangleMesh& mesh, const Pose& X_WM,
                                 const Eigen::Vector3f& color) {
  rendering::MeshInstance m;
  m.mesh = r->AddMesh(mesh);
  m.X_WM = X_WM;
  m.color = color;
  return m;
}

// A bar from a to b (world), square cross-section `thickness`.
rendering::MeshInstance Bar(rendering::Renderer* r, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, double thickness,
                            const Eigen::Vector3f& color) {
  const Eigen::Vector3d d = b - a;
  Pose X = Pose::Identity();
  X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), d.normalized())
                   .toRotationMatrix();
  X.translation() = 0.5 * (a + b);
  return Instance(
      r, rendering::MakeBoxMesh(Eigen::Vector3d(std::max(d.norm(), 1e-4), thickness, thickness)), X,
      color);
}

// A cylinder of `radius` from a to b (world); nothing if they coincide.
void AddRod(rendering::Renderer* r, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
            double radius, const Eigen::Vector3f& color, rendering::SceneSnapshot* scene) {
  const Eigen::Vector3d d = b - a;
  if (d.norm() < 1e-6) return;
  Pose X = Pose::Identity();
  X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
  X.translation() = 0.5 * (a + b);
  scene->meshes.push_back(Instance(r, rendering::MakeCylinderMesh(radius, d.norm(), 24), X, color));
}

// The arm at the solution for X_WE: a rod between consecutive joint frames (base, joints,
// flange, hand), a ball at each joint, a pedestal under the base and a gripper glyph at E.
// Returns the points drawn (to frame the picture); none if the pose is out of the arm's reach.
std::vector<Eigen::Vector3d> DrawArm(rendering::Renderer* r, const kinematics::ArmModel& arm,
                                     const Pose& X_WE, double opening,
                                     rendering::SceneSnapshot* scene) {
  const kinematics::ReachResult reach = kinematics::CheckPoseReachable(arm, X_WE);
  const Eigen::Vector3d p = X_WE.translation();
  std::printf("  arm            %s, hand at (%.3f, %.3f, %.3f): %s\n", arm.name().c_str(), p.x(),
              p.y(), p.z(), reach.message.c_str());
  if (!reach.reachable) return {};
  const Eigen::VectorXd q = reach.q.col(0);
  std::printf("  joints         ");
  for (int i = 0; i < arm.num_joints(); ++i) std::printf("%s%.3f", i ? " " : "", q[i]);
  std::printf(" rad\n");
  const std::vector<Pose> frames = kinematics::CalcArmFrames(arm, q);
  const Eigen::Vector3f link_color(0.92f, 0.92f, 0.95f), joint_color(0.25f, 0.25f, 0.3f);
  std::vector<Eigen::Vector3d> points;
  // the links, the joints, the pedestal
  for (size_t i = 0; i + 1 < frames.size(); ++i) {
    const bool hand = i + 2 == frames.size();
    AddRod(r, frames[i].translation(), frames[i + 1].translation(), hand ? 0.012 : 0.035,
           link_color, scene);
  }
  for (size_t i = 1; i + 2 < frames.size(); ++i) {
    Pose X = Pose::Identity();
    X.translation() = frames[i].translation();
    scene->meshes.push_back(Instance(r, rendering::MakeSphereMesh(0.045, 2), X, joint_color));
  }
  Pose X_pedestal = frames.front();
  X_pedestal.translate(Eigen::Vector3d(0, 0, 0.02));
  scene->meshes.push_back(
      Instance(r, rendering::MakeCylinderMesh(0.1, 0.04), X_pedestal, joint_color));
  for (const Pose& X : frames) points.push_back(X.translation());
  // the gripper at E: two fingers, the palm bar
  const Eigen::Vector3f hand_color(0.1f, 0.45f, 0.95f);
  auto at = [&](double y, double z) { return Eigen::Vector3d(X_WE * Eigen::Vector3d(0, y, z)); };
  const double w = 0.5 * opening;
  scene->meshes.push_back(Bar(r, at(w, 0.01), at(w, -0.04), 0.006, hand_color));
  scene->meshes.push_back(Bar(r, at(-w, 0.01), at(-w, -0.04), 0.006, hand_color));
  scene->meshes.push_back(Bar(r, at(-w, -0.04), at(w, -0.04), 0.006, hand_color));
  return points;
}

void Run(const ShowArgs& a) {
  const std::string root = ScenariosDir();
  const auto object =
      scenarios::LoadObject(scenarios::ResolveObjectFile(a.object, root + "/objects"));
  const scenarios::TaskSpec task = scenarios::ResolveTask(a.task, root + "/tasks");
  CreateOutputFolders({a.out});
  const scenarios::ObjectSpec& spec = object->spec;
  const scenarios::OrientedBox& region = spec.GraspRegion(task.name);
  std::vector<scenarios::GraspCandidate> candidates;
  std::vector<assessment::ScoredCandidate> results;
  if (!a.candidates.empty()) {
    candidates = scenarios::ReadCandidates(a.candidates, a.detector.Format(), a.detector.Import())
                     .candidates;
  }
  if (!a.results.empty()) {
    results = assessment::ReadScoreResults(a.results);
    for (const auto& r : results) candidates.push_back(r.grasp);
  }
  const ResultColors colors(results, a.color_by == "confidence");
  const auto baseline = scenarios::FindBaseline(candidates, region);
  // the arm file and the hand pose are read before anything is drawn
  std::optional<kinematics::ArmModel> arm;
  if (!a.arm.empty()) arm = kinematics::LoadArmModel(a.arm);
  if (!a.arm_pose.empty()) ParsePose(a.arm_pose, "--arm-pose");
  rendering::Renderer renderer;
  rendering::SceneSnapshot scene;
  // the table
  {
    Pose X = Pose::Identity();
    X.translation() << task.table.center, -0.5 * task.table.thickness;
    scene.meshes.push_back(Instance(
        &renderer,
        rendering::MakeBoxMesh(Eigen::Vector3d(2 * task.table.half_size.x(),
                                               2 * task.table.half_size.y(), task.table.thickness)),
        X, {0.55f, 0.42f, 0.3f}));
  }
  // the object, each triangle coloured by the smallest part that holds it
  std::vector<size_t> order(spec.parts.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) {
    return spec.parts[x].CalcVolume() < spec.parts[y].CalcVolume();
  });
  std::vector<TriangleMesh> pieces(spec.parts.size() + 1);
  for (const TriangleMesh& mesh : object->geometry.visual) {
    std::vector<TriangleMesh> split(pieces.size());
    for (auto& s : split) s.vertices = mesh.vertices;
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const Eigen::Vector3d c =
          (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3;
      size_t slot = spec.parts.size();
      for (size_t i : order) {
        if (spec.parts[i].Contains(c, 1.5e-3)) {
          slot = i;
          break;
        }
      }
      split[slot].triangles.push_back(t);
    }
    for (size_t i = 0; i < split.size(); ++i) {
      if (!split[i].empty()) pieces[i].Append(split[i]);
    }
  }
  const Eigen::Vector3f base_color = spec.color.cast<float>();
  std::printf("sagat show: %s on the table, task %s\n", spec.name.c_str(), task.name.c_str());
  int color_index = 0;
  // the legend names every part drawn and G*, then what the candidates' colours mean
  std::vector<rendering::LegendEntry> legend;
  for (size_t i = 0; i < pieces.size(); ++i) {
    const bool is_body =
        i == spec.parts.size() || spec.parts[i].name == "body" || spec.parts[i].name == "bowl";
    const Eigen::Vector3f color = is_body ? base_color : kPartColors[color_index++ % 6];
    if (i < spec.parts.size()) {
      std::printf("  part %-9s %5zu triangles, colour (%.2f, %.2f, %.2f)\n",
                  spec.parts[i].name.c_str(), pieces[i].triangles.size(), color.x(), color.y(),
                  color.z());
    }
    if (!pieces[i].empty()) {
      scene.meshes.push_back(Instance(&renderer, pieces[i], task.X_WO, color));
      if (i < spec.parts.size()) legend.push_back({spec.parts[i].name, ResultColors::Bytes(color)});
    }
  }
  legend.push_back({"G* (" + task.name + ")", ResultColors::Bytes(kGStarColor)});
  // G*: the box's twelve edges
  const Pose X_WB = task.X_WO * region.X_OB;
  const Eigen::Vector3d& h = region.half_size;
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector3d p = h;
      p[(axis + 1) % 3] *= (k & 1) ? 1 : -1;
      p[(axis + 2) % 3] *= (k & 2) ? 1 : -1;
      Eigen::Vector3d q = p;
      p[axis] = -h[axis];
      q[axis] = h[axis];
      scene.meshes.push_back(Bar(&renderer, X_WB * p, X_WB * q, 0.0015, kGStarColor));
    }
  }
  // candidates, best first: two fingers, a cross bar, a stem
  std::vector<size_t> drawn(candidates.size());
  for (size_t i = 0; i < drawn.size(); ++i) drawn[i] = i;
  // best first: by detector score, or by C when coloured by it
  auto rank = [&](size_t i) {
    return colors.by_confidence ? results[i].confidence : candidates[i].score;
  };
  std::stable_sort(drawn.begin(), drawn.end(),
                   [&](size_t x, size_t y) { return rank(x) > rank(y); });
  if (static_cast<int>(drawn.size()) > a.max_draw) drawn.resize(a.max_draw);
  if (baseline && std::find(drawn.begin(), drawn.end(), *baseline) == drawn.end())
    drawn.push_back(*baseline);
  int in_region_drawn = 0;
  for (size_t i : drawn) {
    const scenarios::GraspCandidate& c = candidates[i];
    const bool inside = scenarios::InGraspRegion(region, c);
    in_region_drawn += inside ? 1 : 0;
    const Eigen::Vector3f color = !results.empty()             ? colors.Of(results[i])
                                  : baseline && i == *baseline ? kBaselineColor
                                  : inside                     ? kInsideColor
                                                               : kOutsideColor;
    const Pose X_WG = task.X_WO * c.X_OG;
    const double w = 0.5 * (c.width > 0 ? c.width : task.gripper.max_opening);
    const double t = baseline && i == *baseline ? 0.004 : 0.0025;
    auto at = [&](double y, double z) { return Eigen::Vector3d(X_WG * Eigen::Vector3d(0, y, z)); };
    scene.meshes.push_back(Bar(&renderer, at(w, 0.01), at(w, -0.02), t, color));
    scene.meshes.push_back(Bar(&renderer, at(-w, 0.01), at(-w, -0.02), t, color));
    scene.meshes.push_back(Bar(&renderer, at(-w, -0.02), at(w, -0.02), t, color));
    scene.meshes.push_back(Bar(&renderer, at(0, -0.02), at(0, -0.045), t, color));
  }
  // two cameras framing the object and G*: oblique from the robot's side, and from above
  Eigen::AlignedBox3d bounds;
  for (const TriangleMesh& m : object->geometry.visual) {
    for (const Eigen::Vector3d& v : m.vertices) bounds.extend(task.X_WO * v);
  }
  // the arm, if asked for, at the hand pose (default: pointing down at the object's top)
  if (arm) {
    Pose X_WE = Pose::Identity();
    if (a.arm_pose.empty()) {
      X_WE.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
      X_WE.translation() << task.X_WO.translation().head<2>(), bounds.max().z();
    } else {
      X_WE = ParsePose(a.arm_pose, "--arm-pose");
    }
    const double opening = task.gripper.max_opening;
    for (const Eigen::Vector3d& p : DrawArm(&renderer, *arm, X_WE, opening, &scene)) {
      bounds.extend(p);
    }
  }
  for (int k = 0; k < 8; ++k) {
    bounds.extend(X_WB * Eigen::Vector3d((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(),
                                         (k & 4) ? h.z() : -h.z()));
  }
  const Eigen::Vector3d center = bounds.center();
  const double radius = 0.5 * bounds.sizes().norm() + 0.03;
  const double distance =
      1.1 * radius / std::sin(0.5 * 2 * std::atan(0.5 * a.height / (525.0 * a.height / 480)));
  const Eigen::Vector3d oblique = Eigen::Vector3d(-0.6, -0.5, 0.62).normalized();
  rendering::RenderedFrame frame;
  std::vector<RgbImage> panels;
  const rendering::Camera side = rendering::MakeKinectCamera(
      a.width, a.height, rendering::LookAt(center + distance * oblique, center));
  renderer.Render(side, scene, &frame);
  panels.push_back(frame.rgb);
  const rendering::Camera top =
      rendering::MakeKinectCamera(a.width, a.height,
                                  rendering::LookAt(center + Eigen::Vector3d(0, 0, distance),
                                                    center, Eigen::Vector3d::UnitX()));
  renderer.Render(top, scene, &frame);
  panels.push_back(frame.rgb);
  if (!results.empty()) {
    for (const rendering::LegendEntry& e : colors.Legend()) legend.push_back(e);
  } else if (!candidates.empty()) {
    legend.push_back({"candidate in G*", ResultColors::Bytes(kInsideColor)});
    legend.push_back({"candidate outside G*", ResultColors::Bytes(kOutsideColor)});
    if (baseline) legend.push_back({"baseline", ResultColors::Bytes(kBaselineColor)});
  }
  rendering::WritePng(a.out,
                      rendering::DrawLegend(rendering::ConcatenateHorizontally(panels), legend));
  std::printf("  G*             %s (green wire box)\n", scenarios::FormatBox(region).c_str());
  if (results.empty()) {
    std::printf("  candidates     %zu read, %zu drawn (%d inside G*, green; others grey)\n",
                candidates.size(), drawn.size(), in_region_drawn);
    if (baseline) std::printf("  baseline       %s (red)\n", candidates[*baseline].id.c_str());
  } else {
    std::printf("  candidates     %zu results, %zu drawn (%d inside G*), coloured by %s:",
                results.size(), drawn.size(), in_region_drawn, a.color_by.c_str());
    for (const rendering::LegendEntry& e : colors.Legend()) std::printf(" %s;", e.label.c_str());
    std::printf(" (legend top right)\n");
  }
  std::printf("  picture        %s (%d x %d: oblique view from the robot's side | top view)\n",
              a.out.c_str(), 2 * a.width + 4, a.height);
}

}  // namespace

void AddShowCommand(CLI::App* app) {
  auto args = std::make_shared<ShowArgs>();
  CLI::App* cmd = app->add_subcommand(
      "show",
      "Draw an object on the table with its parts, the task's G* and grasp candidates (PNG)");
  cmd->add_option("--object", args->object, "object: a catalogue name or an object file")
      ->required();
  cmd->add_option("--task", args->task, "task: pour, shake, handover, or a task file")
      ->capture_default_str();
  CLI::Option* candidates =
      cmd->add_option("--candidates", args->candidates, "candidate file to draw")
          ->check(CLI::ExistingFile);
  cmd->add_option("--results", args->results,
                  "results of sagat score or batch (JSON Lines): draw their candidates, coloured "
                  "by --color-by, with a legend")
      ->check(CLI::ExistingFile)
      ->excludes(candidates);
  cmd->add_option("--color-by", args->color_by,
                  "with --results: success (the ground truth) or confidence (C, viridis)")
      ->check(CLI::IsMember({"success", "confidence"}))
      ->capture_default_str();
  AddDetectorOptions(cmd, &args->detector, "--candidates");
  cmd->add_option("--max-draw", args->max_draw,
                  "draw at most this many candidates (best scores first)")
      ->check(kPositive)
      ->capture_default_str();
  cmd->add_option("--out", args->out, "picture to write (PNG)")->required();
  cmd->add_option("--arm", args->arm,
                  "arm file (e.g. scenarios/robots/panda.yaml): draw the arm at --arm-pose")
      ->check(CLI::ExistingFile);
  cmd->add_option("--arm-pose", args->arm_pose,
                  "hand pose X_WE for --arm, \"x y z qx qy qz qw\" (default: pointing down at "
                  "the object's top)");
  cmd->callback([args] { Run(*args); });
}

}  // namespace sagat::tools
