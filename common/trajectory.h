#pragma once
/// @file
/// End-effector pose trajectories X_WE(t) and their CSV form `t,x,y,z,qx,qy,qz,qw` (seconds,
/// metres, unit quaternion in ROS order). A header line is optional; when present it names the
/// columns, which may then come in any order (`t,qw,qx,qy,qz,x,y,z` reads the same).

#include <string>
#include <vector>

#include "sagat/common/pose.h"

namespace sagat {

/// A time-stamped sequence of poses with strictly increasing times. Value type; immutable after
/// construction, so safe to share read-only between threads.
class PoseTrajectory {
 public:
  PoseTrajectory() = default;
  /// @param[in] times strictly increasing (s).
  /// @param[in] poses one per time.
  /// @throws InputError if sizes differ, fewer than 2 samples, or times are not increasing.
  PoseTrajectory(std::vector<double> times, std::vector<Pose> poses);

  size_t size() const { return times_.size(); }
  bool empty() const { return times_.empty(); }
  double start_time() const { return times_.front(); }
  double end_time() const { return times_.back(); }
  double duration() const { return end_time() - start_time(); }
  const std::vector<double>& times() const { return times_; }
  const std::vector<Pose>& poses() const { return poses_; }

  /// Pose at time t: linear in position, slerp in rotation; held constant outside the range.
  Pose Sample(double t) const;

  /// The same path with every pose premultiplied: X' = X_new_old * X.
  PoseTrajectory Transformed(const Pose& X_new_old) const;

 private:
  std::vector<double> times_;
  std::vector<Pose> poses_;
};

/// Reads a trajectory CSV, its columns by the header's names when it has one. Quaternion signs
/// are made continuous (q and −q are one rotation).
/// @throws InputError naming the file, line and field for a header that is not the eight
///   names in some order (quoting it), ragged rows, non-numbers, NaN,
///   a zero or non-unit quaternion, non-increasing or duplicate times, or fewer than 2 rows.
PoseTrajectory ReadTrajectoryCsv(const std::string& path);

/// Writes a trajectory CSV with header `t,x,y,z,qx,qy,qz,qw` (full double precision), through a
/// temporary file renamed into place so a failure leaves no half-written file.
/// @throws InputError if the file cannot be written.
void WriteTrajectoryCsv(const std::string& path, const PoseTrajectory& trajectory);

}  // namespace sagat
