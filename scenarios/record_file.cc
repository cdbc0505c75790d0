#include "sagat/scenarios/record_file.h"

#include <array>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "sagat/common/atomic_file.h"
#include "sagat/common/error.h"
#include "sagat/common/internal/json_fields.h"
#include "sagat/common/internal/json_reader.h"
#include "sagat/common/read_file.h"
#include "sagat/physics/world.h"
#include "sagat/scenarios/rollout_camera.h"

namespace sagat::scenarios {
namespace {

Pose PoseFrom(const nlohmann::json& v, const std::string& file, const std::string& field) {
  if (!v.is_array() || v.size() != 7)
    ThrowInputError(file, field, "expected [x, y, z, qx, qy, qz, qw]");
  Vector7d x;
  for (int i = 0; i < 7; ++i) x[i] = v[i].get<double>();
  return PoseFromXyzQxyzw(x, field);
}

}  // namespace

RecordedFrame ReadRecordFrame(const std::string& path, double t) {
  const nlohmann::json j = ::sagat::internal::ParseJson(ReadWholeFile(path, "the record"), path);
  if (j.value("format", "") != kRolloutFormat) {
    ThrowInputError(
        path, "format",
        std::string("expected '") + kRolloutFormat + "', got '" + j.value("format", "") + "'");
  }
  RecordedFrame f;
  try {
    f.object_file = j.at("object").at("file").get<std::string>();
    f.task_file = j.at("settings").value("task_file", "");
    const auto& frames = j.at("frames");
    const auto& times = frames.at("t");
    if (times.empty()) ThrowInputError(path, "frames.t", "the record has no frame");
    // the frame nearest to t
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < times.size(); ++i) {
      const double d = std::abs(times[i].get<double>() - t);
      if (d < best) {
        best = d;
        f.index = static_cast<int>(i);
      }
    }
    f.t = times[f.index].get<double>();
    f.X_WO = PoseFrom(frames.at("object_pose")[f.index], path, "frames.object_pose");
    const std::string phase = frames.at("phase")[f.index].get<std::string>();
    f.has_gripper = phase != "settle";
    if (f.has_gripper) {
      f.X_WE = PoseFrom(frames.at("gripper_pose")[f.index], path, "frames.gripper_pose");
      if (frames.contains("opening_mm"))
        f.opening = 1e-3 * frames["opening_mm"].at(f.index).get<double>();
    }
    if (j.contains("particles")) {
      for (const auto& p : j["particles"].at(f.index)) f.particles.emplace_back(p[0], p[1], p[2]);
    }
    if (j.contains("camera")) {
      const auto& c = j["camera"];
      rendering::Camera camera;
      camera.width = c.at("width");
      camera.height = c.at("height");
      camera.fx = c.at("fx");
      camera.fy = c.at("fy");
      camera.cx = c.at("cx");
      camera.cy = c.at("cy");
      camera.X_WC = PoseFrom(c.at("pose"), path, "camera.pose");
      f.camera = camera;
    }
    if (j.contains("action_region") && j["action_region"].contains("region")) {
      try {
        f.camera_region = ParseCameraRegion(j["action_region"]["region"].get<std::string>(),
                                            "action_region.region");
      } catch (const InputError& e) {
        ThrowInputError(path, "", e.what());
      }
    }
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(path, "", std::string("malformed record: ") + e.what());
  }
  return f;
}

// ----- the writer -----

namespace {

nlohmann::json PoseJson(const Pose& X) {
  const Vector7d v = PoseToXyzQxyzw(X);
  return nlohmann::json(std::vector<double>(v.data(), v.data() + 7));
}

// the task's settings the rollout ran with: every listed field of each settings struct
nlohmann::json SettingsJson(const RolloutRecord& r) {
  using nlohmann::json;
  using ::sagat::internal::FieldsToJson;
  const TaskSpec& t = r.task;
  json physics = FieldsToJson(t.physics, "physics");
  physics["broadphase"] = "btAxisSweep3";
  physics["precision"] = physics::BulletPrecision();
  json liquid = FieldsToJson(t.liquid, "liquid");
  liquid["particles"] = r.num_particles;
  json target = nullptr;
  if (t.has_target) {
    target = {{"pose", PoseJson(t.X_WT)},
              {"shape", FieldsToJson(t.target_shape, "target.shape")},
              {"friction", t.target_friction}};
  }
  return {
      {"task", t.name},
      {"task_file", t.file},
      {"physics", physics},
      {"gripper", FieldsToJson(t.gripper, "gripper")},
      {"liquid", liquid},
      {"table", FieldsToJson(t.table, "table")},
      {"timing",
       {{"settle", t.settle_time},
        {"close", t.close_time},
        {"hold", t.hold_time},
        {"blend", t.blend_time},
        {"frame_rate", t.frame_rate}}},
      {"object_pose", PoseJson(t.X_WO)},
      {"target_pose", t.has_target ? PoseJson(t.X_WT) : json(nullptr)},
      {"target", target},
  };
}

// per-frame series: times, phases, poses, grip, slip and the particles' fates
nlohmann::json FramesJson(const RolloutRecord& r) {
  using nlohmann::json;
  json frames;
  std::vector<double> times, force, opening_mm, slip_mm, slip_deg, offset_mm, angle_deg;
  std::vector<std::string> phases;
  json object_poses = json::array(), hand_poses = json::array();
  std::array<std::vector<int>, physics::kNumParticleFates> fate_series;
  for (const RolloutFrame& f : r.frames) {
    times.push_back(f.t);
    phases.push_back(PhaseName(f.phase));
    object_poses.push_back(PoseJson(f.X_WO));
    hand_poses.push_back(PoseJson(f.X_WE));
    force.push_back(f.grip_force);
    opening_mm.push_back(1e3 * f.opening);
    slip_mm.push_back(1e3 * f.slip_distance);
    slip_deg.push_back(f.slip_angle * 180 / M_PI);
    offset_mm.push_back(1e3 * f.in_hand_offset);
    angle_deg.push_back(f.in_hand_angle * 180 / M_PI);
    for (int k = 0; k < physics::kNumParticleFates; ++k) fate_series[k].push_back(f.fates[k]);
  }
  frames["t"] = times;
  frames["phase"] = phases;
  frames["object_pose"] = object_poses;
  frames["gripper_pose"] = hand_poses;
  frames["grip_force_N"] = force;
  frames["opening_mm"] = opening_mm;
  frames["slip_mm"] = slip_mm;
  frames["slip_deg"] = slip_deg;
  frames["in_hand_offset_mm"] = offset_mm;
  frames["in_hand_rotation_deg"] = angle_deg;
  for (int k = 0; k < physics::kNumParticleFates; ++k) {
    frames["fates"][physics::FateName(static_cast<physics::ParticleFate>(k))] = fate_series[k];
  }
  return frames;
}

// the camera and the action region's per-frame states (a rollout with a camera)
nlohmann::json CameraJson(const RolloutRecord& r) {
  using nlohmann::json;
  const rendering::Camera& c = r.camera;
  json out;
  out["camera"] = {
      {"width", c.width}, {"height", c.height},      {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx},
      {"cy", c.cy},       {"pose", PoseJson(c.X_WC)}};
  std::vector<int> visible;
  std::vector<double> area, fraction, orientation;
  json centroid = json::array(), box = json::array(), gap = json::array(), gap_m = json::array();
  for (const rendering::ActionRegionState& a : r.action_region) {
    gap.push_back(std::isfinite(a.gripper_gap_px) ? json(a.gripper_gap_px) : json(nullptr));
    gap_m.push_back(std::isfinite(a.gripper_gap_m) ? json(a.gripper_gap_m) : json(nullptr));
    visible.push_back(a.visible ? 1 : 0);
    area.push_back(a.area_px);
    fraction.push_back(a.area_fraction);
    orientation.push_back(a.orientation_rad);
    centroid.push_back(a.visible ? json({a.centroid_px.x(), a.centroid_px.y()}) : json(nullptr));
    box.push_back(
        {a.bounding_box.x, a.bounding_box.y, a.bounding_box.width, a.bounding_box.height});
  }
  json occupancy = json::array();
  for (const auto& cells : r.action_region_occupancy) occupancy.push_back(cells);
  out["action_region"] = {{"region", CameraRegionName(r.camera_region)},
                          {"occupancy_grid", {kOccupancyRows, kOccupancyColumns}},
                          {"occupancy", occupancy},
                          {"visible", visible},
                          {"area_px", area},
                          {"area_fraction", fraction},
                          {"centroid_px", centroid},
                          {"orientation_rad", orientation},
                          {"bounding_box", box},
                          {"gripper_gap_px", gap},
                          {"gripper_gap_m", gap_m}};
  return out;
}

// the final frame's fates, in-hand motion and object pose
nlohmann::json FinalJson(const RolloutRecord& r) {
  using nlohmann::json;
  json final_state;
  if (!r.frames.empty()) {
    const RolloutFrame& f = r.final_frame();
    for (int k = 0; k < physics::kNumParticleFates; ++k) {
      const char* name = physics::FateName(static_cast<physics::ParticleFate>(k));
      final_state["fates"][name] = f.fates[k];
      final_state["fractions"][name] = r.num_particles ? double(f.fates[k]) / r.num_particles : 0.0;
    }
    final_state["in_hand_offset_mm"] = 1e3 * f.in_hand_offset;
    final_state["in_hand_rotation_deg"] = f.in_hand_angle * 180 / M_PI;
    final_state["slip_mm"] = 1e3 * f.slip_distance;
    final_state["slip_deg"] = f.slip_angle * 180 / M_PI;
    final_state["object_pose"] = PoseJson(f.X_WO);
  }
  final_state["drop_time"] = r.drop_time;
  return final_state;
}

// wall-clock times (not reproducible)
nlohmann::json TimingJson(const RolloutRecord& r) {
  const RolloutTiming& tm = r.timing;
  return {{"build_s", tm.build},
          {"settle_s", tm.settle},
          {"close_s", tm.close},
          {"task_s", tm.task},
          {"hold_s", tm.hold},
          {"observer_s", tm.observer},
          {"total_s", tm.total},
          {"settle_shared", tm.settle_shared},
          {"steps", tm.steps},
          {"task_ms_per_step", tm.task_steps ? 1e3 * tm.task / tm.task_steps : 0.0}};
}

}  // namespace

std::string RecordToJson(const RolloutRecord& r, bool include_timing) {
  using nlohmann::json;
  json j;
  j["format"] = kRolloutFormat;
  j["status"] = StatusName(r.status);
  j["message"] = r.message;
  j["seed"] = r.seed;
  j["object"] = {{"name", r.object_name}, {"file", r.object_file}};
  j["grasp"] = {{"id", r.grasp.id},
                {"pose", PoseJson(r.grasp.X_OG)},
                {"width", r.grasp.width},
                {"score", r.grasp.score}};
  j["trajectory"] = {{"frame", TrajectoryFrameName(r.trajectory_frame)},
                     {"duration", r.trajectory_duration},
                     {"start_time", r.task_start_time}};
  j["settings"] = SettingsJson(r);
  j["frames"] = FramesJson(r);
  if (!r.particle_positions.empty()) {
    json all = json::array();
    for (const auto& frame : r.particle_positions) {
      json positions = json::array();
      for (const auto& p : frame) positions.push_back({p.x(), p.y(), p.z()});
      all.push_back(positions);
    }
    j["particles"] = all;
  }
  if (r.has_camera) j.update(CameraJson(r));
  j["final"] = FinalJson(r);
  if (include_timing) j["timing"] = TimingJson(r);
  return j.dump(1);
}

void WriteRecord(const std::string& path, const RolloutRecord& record) {
  WriteFileAtomically(path, RecordToJson(record) + "\n");
}

rendering::Camera DrawRecordedFrame(const RecordedFrame& f,
                                    const std::optional<rendering::Camera>& camera,
                                    rendering::CameraView* view) {
  SAGAT_DEMAND(view != nullptr);
  const auto object = LoadObject(f.object_file);
  const TaskSpec task = f.task_file.empty() ? DefaultPourTask() : LoadTaskSpec(f.task_file);
  const rendering::Camera used = camera ? *camera : f.camera ? *f.camera : task.camera;
  CameraOutputs outputs;
  outputs.all_images = true;  // colour, labels and depth
  RolloutCamera rollout_camera(view, used, *object, task, outputs, f.camera_region);
  // the recorded frame as the rollout's camera observes it
  RolloutFrame frame;
  frame.t = f.t;
  frame.X_WO = f.X_WO;
  frame.X_WE = f.X_WE;
  SceneState state;
  state.frame = &frame;
  state.has_gripper = f.has_gripper;
  if (f.has_gripper) state.gripper = physics::CalcGripperGeometry(task.gripper, f.X_WE, f.opening);
  state.particles = &f.particles;
  rollout_camera.Observe(state);
  return used;
}

}  // namespace sagat::scenarios
