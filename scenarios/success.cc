#include "sagat/scenarios/success.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

namespace sagat::scenarios {
namespace {

constexpr double kDegree = M_PI / 180;
constexpr double kSampleSpacing = 1e-3;  // m, surface samples of boxes

std::string Format(const char* format, double a, double b) {
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), format, a, b);
  return buffer;
}

// A criterion value ≤ (at_most) or ≥ a threshold, with its text in display units.
CriterionResult Check(const std::string& name, const std::string& label, double value,
                      double threshold, bool at_most, const std::string& unit) {
  CriterionResult c;
  c.name = name;
  c.value = value;
  c.threshold = threshold;
  c.at_most = at_most;
  c.unit = unit;
  c.passed = at_most ? value <= threshold : value >= threshold;
  const char* op = at_most ? (c.passed ? "≤" : ">") : (c.passed ? "≥" : "<");
  double scale = 1;
  const char* shown = "";
  if (unit == "fraction") {
    scale = 100, shown = " %";
  } else if (unit == "m") {
    scale = 1e3, shown = " mm";
  } else if (unit == "rad") {
    scale = 1 / kDegree, shown = " deg";
  }
  // shown to 3 significant digits, rounding-off noise below a micro-unit shown as 0
  auto round = [](double v) { return std::round(v * 1e6) / 1e6; };
  char buffer[200];
  std::snprintf(buffer, sizeof(buffer), "%s %.3g%s %s %.3g%s", label.c_str(), round(scale * value),
                shown, op, round(scale * threshold), shown);
  c.text = buffer;
  return c;
}

CriterionResult CheckStatus(const RolloutRecord& record) {
  CriterionResult c;
  c.name = "status";
  c.value = record.status == RolloutStatus::kOk ? 0 : 1;
  c.threshold = 0;
  c.passed = record.status == RolloutStatus::kOk;
  c.text = std::string("status ") + StatusName(record.status);
  if (!record.message.empty()) c.text += " (" + record.message + ")";
  return c;
}

double LeftSource(const RolloutRecord& r) {
  if (r.num_particles == 0) return 0;
  return 1.0 - double(physics::AtFate(r.final_frame().fates, physics::ParticleFate::kInSource)) /
                   r.num_particles;
}

// Distance from p_O to a part (0 inside).
double DistanceToPart(const ObjectPart& part, const Eigen::Vector3d& p_O) {
  const Eigen::Vector3d p = part.X_OP.inverse() * p_O;
  if (part.kind == ObjectPart::Kind::kBox) {
    const Eigen::Vector3d d = (p.cwiseAbs() - part.half_size).cwiseMax(0.0);
    return d.norm();
  }
  const double radial = std::max(0.0, std::hypot(p.x(), p.y()) - part.half_size.x());
  const double axial = std::max(0.0, std::abs(p.z()) - part.half_size.z());
  return std::hypot(radial, axial);
}

// Calls f(p_B) for samples on the surface of a box of half extents h, at most `spacing` apart.
template <typename F>
void ForEachSurfaceSample(const Eigen::Vector3d& h, double spacing, F&& f) {
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::ceil(2 * h[a] / spacing)));
  auto coordinate = [&](int a, int i) { return -h[a] + 2 * h[a] * i / n[a]; };
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (const double side : {-1.0, 1.0}) {
      for (int i = 0; i <= n[b]; ++i) {
        for (int j = 0; j <= n[c]; ++j) {
          Eigen::Vector3d p;
          p[a] = side * h[a];
          p[b] = coordinate(b, i);
          p[c] = coordinate(c, j);
          f(p);
        }
      }
    }
  }
}

// In-hand pose of the object at a frame.
Pose InHand(const RolloutFrame& f) { return f.X_WE.inverse() * f.X_WO; }

void EvaluatePour(const RolloutRecord& r, const PourCriteria& c, SuccessReport* report) {
  const PourJudgement j = FindPourJudgement(r);
  report->judged_at = j.t;
  const RolloutFrame& f = r.frames[j.frame];
  // the object may leave the hand once the pour is over
  if (j.dropped_after_pour) {
    CriterionResult& status = report->criteria.front();
    status.passed = true;
    status.value = 0;
    char text[160];
    std::snprintf(text, sizeof(text), "status %s after the pour was over (judged at t = %.2f s)",
                  StatusName(r.status), j.t);
    status.text = text;
  }
  const double n = std::max(1, r.num_particles);
  const double in_target =
      r.num_particles ? physics::AtFate(f.fates, physics::ParticleFate::kInTarget) / n : 0.0;
  const double spilled = r.num_particles ? physics::Spilled(f.fates) / n : 0.0;
  report->criteria.push_back(
      Check("in_target", "in target", in_target, c.min_in_target, false, "fraction"));
  report->criteria.push_back(Check("spilled", "spilled", spilled, c.max_spilled, true, "fraction"));
}

void EvaluateShake(const RolloutRecord& r, const ShakeCriteria& c, SuccessReport* report) {
  report->criteria.push_back(
      Check("left_source", "left the source", LeftSource(r), c.max_left_source, true, "fraction"));
  // the largest in-hand motion once the grasp closed
  double offset = 0, angle = 0;
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  for (const RolloutFrame& f : r.frames) {
    if (f.phase == Phase::kTask || f.phase == Phase::kHold) {
      offset = std::max(offset, f.in_hand_offset);
      angle = std::max(angle, f.in_hand_angle);
    }
    t.push_back(f.t - r.task_start_time);
    p.push_back(f.X_WO.translation());
  }
  report->criteria.push_back(
      Check("in_hand_offset", "moved in the hand", offset, c.max_in_hand_offset, true, "m"));
  report->criteria.push_back(
      Check("in_hand_angle", "turned in the hand", angle, c.max_in_hand_angle, true, "rad"));
  // the oscillation's amplitude against the demonstration's
  const double amplitude = CalcOscillationAmplitude(t, p, c.axis, c.window_start, c.window_end);
  CriterionResult ratio = Check("amplitude_ratio", "amplitude", amplitude / c.demo_amplitude,
                                c.min_amplitude_ratio, false, "fraction");
  ratio.text +=
      Format(" of the demonstrated (%.1f mm of %.1f mm)", 1e3 * amplitude, 1e3 * c.demo_amplitude);
  report->criteria.push_back(ratio);
}

void EvaluateHandover(const RolloutRecord& r, const HandoverCriteria& c, const ObjectModel& object,
                      SuccessReport* report) {
  const RolloutFrame& f = r.final_frame();
  report->criteria.push_back(Check("position_error", "off the handover position",
                                   (f.X_WO.translation() - c.p_WO_goal).norm(),
                                   c.max_position_error, true, "m"));
  const double cos_tilt = std::clamp(f.X_WO.linear().col(2).z(), -1.0, 1.0);
  report->criteria.push_back(Check("tilt", "tilted", std::acos(cos_tilt), c.max_tilt, true, "rad"));
  // in-hand motion over the last stable_window seconds
  const RolloutFrame* first = nullptr;
  double offset = 0, angle = 0;
  for (const RolloutFrame& g : r.frames) {
    if (g.t < f.t - c.stable_window - 1e-9 || g.X_WE.matrix() == Pose::Identity().matrix())
      continue;
    if (!first) first = &g;
    const Pose X_EO0 = InHand(*first), X_EO = InHand(g);
    offset = std::max(offset, (X_EO.translation() - X_EO0.translation()).norm());
    angle = std::max(angle, Eigen::AngleAxisd(X_EO0.linear().transpose() * X_EO.linear()).angle());
  }
  report->criteria.push_back(Check("window_offset", "moved in the hand at the end", offset,
                                   c.max_window_offset, true, "m"));
  report->criteria.push_back(Check("window_angle", "turned in the hand at the end", angle,
                                   c.max_window_angle, true, "rad"));
  // the receiver's part clear of the gripper
  // the pads where the physics had them (the record's opening), else closed onto the object
  const double opening = r.grasp.width > 0 ? r.grasp.width : r.task.gripper.max_opening;
  const physics::GripperGeometry gripper =
      f.opening > 0 ? physics::CalcGripperGeometry(r.task.gripper, f.X_WE, f.opening)
                    : CalcClosedGripper(object, f.X_WE, f.X_WO, r.task.gripper, opening);
  const ObjectPart receiver = CalcReceiverPart(object);
  CriterionResult clearance =
      Check("clearance", "gripper to the " + receiver.name,
            CalcClearance(gripper, receiver, f.X_WO), c.min_clearance, false, "m");
  report->criteria.push_back(clearance);
  report->criteria.push_back(
      Check("left_source", "left the source", LeftSource(r), c.max_left_source, true, "fraction"));
}

}  // namespace

PourJudgement FindPourJudgement(const RolloutRecord& r) {
  PourJudgement j;
  j.frame = r.frames.size() - 1;
  j.t = r.frames.back().t;
  // the frames while the object was held
  size_t end = r.frames.size();
  if (r.status == RolloutStatus::kObjectDropped && r.drop_time >= 0) {
    end = 0;
    while (end < r.frames.size() && r.frames[end].t < r.drop_time) ++end;
  }
  if (end == 0) return j;
  // the source's last change while held, and the first frame after it with no liquid in flight
  auto in_source = [&](size_t i) {
    return physics::AtFate(r.frames[i].fates, physics::ParticleFate::kInSource);
  };
  size_t last_change = 0;
  for (size_t i = 1; i < end; ++i) {
    if (in_source(i) != in_source(i - 1)) last_change = i;
  }
  const int left = r.num_particles - in_source(end - 1);
  for (size_t i = last_change; i < end; ++i) {
    if (physics::AtFate(r.frames[i].fates, physics::ParticleFate::kInFlight) != 0) continue;
    if (r.frames[i].phase != Phase::kTask && r.frames[i].phase != Phase::kHold) continue;
    if (r.status == RolloutStatus::kObjectDropped) {
      // a drop after the pour is over does not count against it
      if (left == 0 || last_change == 0) return j;
      j.dropped_after_pour = true;
    } else if (r.status != RolloutStatus::kOk) {
      return j;
    }
    j.frame = i;
    j.t = r.frames[i].t;
    return j;
  }
  return j;
}

const CriterionResult* SuccessReport::Find(const std::string& name) const {
  for (const CriterionResult& c : criteria) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

SuccessReport EvaluateSuccess(const RolloutRecord& record, const TaskSpec& task,
                              const ObjectModel& object) {
  SuccessReport report;
  report.kind = task.kind;
  if (record.frames.empty() && record.status != RolloutStatus::kOk) {
    report.criteria.push_back(CheckStatus(record));  // e.g. unreachable: nothing was simulated
  } else if (record.frames.empty()) {
    CriterionResult c;
    c.name = "frames";
    c.text = "no frames";
    if (!record.message.empty()) c.text += " (" + record.message + ")";
    report.criteria.push_back(c);
  } else {
    report.criteria.push_back(CheckStatus(record));
    switch (task.kind) {
      case TaskKind::kPour:
        EvaluatePour(record, task.pour, &report);
        break;
      case TaskKind::kShake:
        EvaluateShake(record, task.shake, &report);
        break;
      case TaskKind::kHandover:
        EvaluateHandover(record, task.handover, object, &report);
        break;
    }
  }
  report.success = true;
  for (const CriterionResult& c : report.criteria) {
    if (!c.passed) {
      report.success = false;
      report.reasons.push_back(c.text);
    }
  }
  return report;
}

std::string SuccessToJson(const SuccessReport& report) {
  using nlohmann::json;
  json j;
  j["task"] = TaskKindName(report.kind);
  j["success"] = report.success;
  j["reasons"] = report.reasons;
  if (report.judged_at >= 0) j["judged_at"] = report.judged_at;
  json criteria = json::array();
  for (const CriterionResult& c : report.criteria) {
    criteria.push_back({{"name", c.name},
                        {"value", c.value},
                        {"threshold", c.threshold},
                        {"at_most", c.at_most},
                        {"passed", c.passed},
                        {"unit", c.unit},
                        {"text", c.text}});
  }
  j["criteria"] = criteria;
  return j.dump(1);
}

double CalcOscillationAmplitude(const std::vector<double>& t,
                                const std::vector<Eigen::Vector3d>& p_W,
                                const Eigen::Vector3d& axis, double t0, double t1) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  int n = 0;
  for (size_t i = 0; i < t.size() && i < p_W.size(); ++i) {
    if (t[i] < t0 - 1e-9 || t[i] > t1 + 1e-9) continue;
    const double s = axis.dot(p_W[i]);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
    ++n;
  }
  return n >= 2 ? 0.5 * (hi - lo) : 0.0;
}

double CalcOscillationAmplitude(const PoseTrajectory& trajectory, const Eigen::Vector3d& axis,
                                double t0, double t1) {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  for (size_t i = 0; i < trajectory.size(); ++i) {
    t.push_back(trajectory.times()[i] - trajectory.start_time());
    p.push_back(trajectory.poses()[i].translation());
  }
  return CalcOscillationAmplitude(t, p, axis, t0, t1);
}

ObjectPart CalcReceiverPart(const ObjectModel& object) {
  const ObjectSpec& spec = object.spec;
  const auto it = spec.action_region.find("handover");
  const ObjectPart* named = it == spec.action_region.end() ? nullptr : spec.FindPart(it->second);
  ObjectPart part;
  if (named) {
    part = *named;
    if (part.name != "body" && part.name != "bowl") return part;
  } else {
    // no parts: the collision boxes' bounding box
    Eigen::AlignedBox3d bounds;
    for (const physics::BoxPiece& b : object.geometry.collision) {
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d corner = b.half_extents.cwiseProduct(
            Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1));
        bounds.extend(b.X_OB * corner);
      }
    }
    part.name = "object";
    part.kind = ObjectPart::Kind::kBox;
    part.X_OP = Pose::Identity();
    part.X_OP.translation() = bounds.center();
    part.half_size = 0.5 * bounds.sizes();
  }
  // the receiver takes the part below the robot's band (G*), kReceiverGap clear of it
  const double h = part.half_size.z();
  const Eigen::Vector3d axis = part.X_OP.linear().col(2);
  const Eigen::Vector3d centre = part.X_OP.translation();
  double top = centre.dot(axis) + h - 0.4 * 2 * h;  // the lower 60 % without a G*
  const auto region = spec.grasp_region.find("handover");
  if (region != spec.grasp_region.end()) {
    const OrientedBox& g = region->second;
    const double g_low = g.X_OB.translation().dot(axis) -
                         g.half_size.dot((g.X_OB.linear().transpose() * axis).cwiseAbs());
    top = g_low - kReceiverGap;
  }
  const double bottom = centre.dot(axis) - h;
  top = std::clamp(top, bottom, centre.dot(axis) + h);
  part.X_OP.translation() = centre + axis * (0.5 * (bottom + top) - centre.dot(axis));
  part.half_size.z() = 0.5 * (top - bottom);
  part.name = "lower " + part.name;
  return part;
}

physics::GripperGeometry CalcClosedGripper(const ObjectModel& object, const Pose& X_WE,
                                           const Pose& X_WO, const physics::GripperParams& gripper,
                                           double opening) {
  const Eigen::Vector3d pad_half = 0.5 * gripper.pad_size;
  // close each pad along ±y_E until it meets the object's boxes within its footprint
  const Pose X_EO = X_WE.inverse() * X_WO;
  double plus = 0, minus = 0;
  for (const physics::BoxPiece& b : object.geometry.collision) {
    const Pose X_EB = X_EO * b.X_OB;
    ForEachSurfaceSample(b.half_extents, kSampleSpacing, [&](const Eigen::Vector3d& p_B) {
      const Eigen::Vector3d p = X_EB * p_B;
      if (std::abs(p.x()) > pad_half.x() || std::abs(p.z()) > pad_half.z()) return;
      if (p.y() >= 0 && p.y() <= 0.5 * opening) plus = std::max(plus, p.y());
      if (p.y() <= 0 && p.y() >= -0.5 * opening) minus = std::max(minus, -p.y());
    });
  }
  const double half_opening = std::max(plus, minus);
  // the boxes as physics::World::AddGripper builds them
  return physics::CalcGripperGeometry(gripper, X_WE, 2 * half_opening);
}

double CalcClearance(const physics::GripperGeometry& gripper, const ObjectPart& part,
                     const Pose& X_WO) {
  const Pose X_OW = X_WO.inverse();
  double best = std::numeric_limits<double>::infinity();
  auto box = [&](const Pose& X_WB, const Eigen::Vector3d& half) {
    const Pose X_OB = X_OW * X_WB;
    ForEachSurfaceSample(half, kSampleSpacing, [&](const Eigen::Vector3d& p_B) {
      best = std::min(best, DistanceToPart(part, X_OB * p_B));
    });
  };
  box(gripper.X_W_palm, gripper.palm_half_extents);
  for (int i = 0; i < 2; ++i) box(gripper.X_W_pad[i], gripper.pad_half_extents);
  return best;
}

}  // namespace sagat::scenarios
