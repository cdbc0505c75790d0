#include "scenarios/record_file.h"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace sagat::scenarios {
namespace {

Pose PoseFrom(const nlohmann::json& v, const std::string& file, const std::string& field) {
  if (!v.is_array() || v.size() != 7) ThrowInputError(file, field, "expected [x, y, z, qx, qy, qz, qw]");
  Vector7d x;
  for (int i = 0; i < 7; ++i) x[i] = v[i].get<double>();
  return PoseFromXyzQxyzw(x, field);
}

}  // namespace

RecordedFrame ReadRecordFrame(const std::string& path, double t) {
  std::ifstream in(path);
  if (!in) ThrowInputError(path, "", "cannot open the record");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(path, "", std::string("not JSON: ") + e.what());
  }
  if (j.value("format", "") != "sagat.rollout/1") {
    ThrowInputError(path, "format", "expected 'sagat.rollout/1', got '" + j.value("format", "") + "'");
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
      if (frames.contains("opening_mm")) f.opening = 1e-3 * frames["opening_mm"].at(f.index).get<double>();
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
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(path, "", std::string("malformed record: ") + e.what());
  }
  return f;
}

}  // namespace sagat::scenarios
