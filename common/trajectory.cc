#include "sagat/common/trajectory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "sagat/common/atomic_file.h"
#include "sagat/common/error.h"

namespace sagat {
namespace {

const char* const kColumns[] = {"t", "x", "y", "z", "qx", "qy", "qz", "qw"};

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

bool IsNumber(const std::string& field) {
  char* end = nullptr;
  std::strtod(field.c_str(), &end);
  return !field.empty() && end == field.c_str() + field.size();
}

// The column of each of kColumns in a header that must name all eight, in any order.
std::array<int, 8> ColumnsFromHeader(const std::vector<std::string>& fields,
                                     const std::string& where, const std::string& header) {
  std::array<int, 8> column_of;
  column_of.fill(-1);
  bool permutation = fields.size() == 8;
  for (size_t i = 0; permutation && i < fields.size(); ++i) {
    const auto name = std::find(std::begin(kColumns), std::end(kColumns), Trim(fields[i]));
    const size_t k = static_cast<size_t>(name - std::begin(kColumns));
    permutation = name != std::end(kColumns) && column_of[k] < 0;
    if (permutation) column_of[k] = static_cast<int>(i);
  }
  if (!permutation) {
    ThrowInputError(where, "header",
                    "'" + header + "' is not the columns t,x,y,z,qx,qy,qz,qw in some order");
  }
  return column_of;
}

}  // namespace

PoseTrajectory::PoseTrajectory(std::vector<double> times, std::vector<Pose> poses)
    : times_(std::move(times)), poses_(std::move(poses)) {
  if (times_.size() != poses_.size()) {
    ThrowInputError("", "trajectory",
                    "got " + std::to_string(times_.size()) + " times but " +
                        std::to_string(poses_.size()) + " poses");
  }
  if (times_.size() < 2) {
    ThrowInputError("", "trajectory",
                    "needs at least 2 samples, got " + std::to_string(times_.size()));
  }
  for (size_t i = 1; i < times_.size(); ++i) {
    if (!(times_[i] > times_[i - 1])) {
      std::ostringstream s;
      s << "times must increase strictly: t[" << i << "] = " << times_[i] << " after t[" << i - 1
        << "] = " << times_[i - 1];
      ThrowInputError("", "t", s.str());
    }
  }
}

Pose PoseTrajectory::Sample(double t) const {
  SAGAT_DEMAND(!times_.empty());
  if (t <= times_.front()) return poses_.front();
  if (t >= times_.back()) return poses_.back();
  const auto upper = std::upper_bound(times_.begin(), times_.end(), t);
  const size_t i = static_cast<size_t>(upper - times_.begin());
  const double s = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
  return Interpolate(poses_[i - 1], poses_[i], s);
}

PoseTrajectory PoseTrajectory::Transformed(const Pose& X_new_old) const {
  std::vector<Pose> poses;
  poses.reserve(poses_.size());
  for (const Pose& X : poses_) poses.push_back(X_new_old * X);
  return PoseTrajectory(times_, std::move(poses));
}

PoseTrajectory ReadTrajectoryCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) ThrowInputError(path, "", "cannot open trajectory file");
  std::vector<double> times;
  std::vector<Pose> poses;
  Eigen::Quaterniond previous_q = Eigen::Quaterniond::Identity();
  // column_of[k]: the file's column holding kColumns[k] (canonical order unless a header says)
  std::array<int, 8> column_of = {0, 1, 2, 3, 4, 5, 6, 7};
  bool header_seen = false;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::vector<std::string> fields = SplitCsvLine(trimmed);
    const std::string where = path + ":" + std::to_string(line_number);
    // a header line (the first line, if its first field is not a number) names the columns
    if (!header_seen && !IsNumber(Trim(fields[0]))) {
      column_of = ColumnsFromHeader(fields, where, trimmed);
      header_seen = true;
      continue;
    }
    header_seen = true;
    if (fields.size() != 8) {
      ThrowInputError(
          where, "row",
          "expected 8 fields (t,x,y,z,qx,qy,qz,qw), got " + std::to_string(fields.size()));
    }
    double v[8];
    for (int k = 0; k < 8; ++k) {
      const std::string field = Trim(fields[column_of[k]]);
      try {
        size_t used = 0;
        v[k] = std::stod(field, &used);
        if (used != field.size()) throw std::invalid_argument(field);
      } catch (const std::exception&) {
        ThrowInputError(where, kColumns[k], "'" + field + "' is not a number");
      }
      if (!std::isfinite(v[k]))
        ThrowInputError(where, kColumns[k], "value is not finite: " + field);
    }
    if (!times.empty() && !(v[0] > times.back())) {
      std::ostringstream s;
      s << std::setprecision(17) << "time " << v[0] << " does not increase (previous "
        << times.back() << ")";
      ThrowInputError(where, "t", s.str());
    }
    Eigen::Quaterniond q;
    try {
      q = CheckedUnitQuaternion(QuaternionFromXyzw(v[4], v[5], v[6], v[7]), "qx,qy,qz,qw");
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
    // keep the sign continuous along the path
    if (!times.empty() && q.dot(previous_q) < 0) q.coeffs() = -q.coeffs();
    previous_q = q;
    times.push_back(v[0]);
    poses.push_back(MakePose(Eigen::Vector3d(v[1], v[2], v[3]), q));
  }
  if (times.size() < 2) {
    ThrowInputError(path, "",
                    "a trajectory needs at least 2 rows, got " + std::to_string(times.size()));
  }
  return PoseTrajectory(std::move(times), std::move(poses));
}

void WriteTrajectoryCsv(const std::string& path, const PoseTrajectory& trajectory) {
  std::ostringstream out;
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  out << "t,x,y,z,qx,qy,qz,qw\n";
  Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();
  for (size_t i = 0; i < trajectory.size(); ++i) {
    const Pose& X = trajectory.poses()[i];
    Eigen::Quaterniond q(X.rotation());
    if (i > 0 && q.dot(previous) < 0) q.coeffs() = -q.coeffs();
    previous = q;
    const Eigen::Vector3d p = X.translation();
    out << trajectory.times()[i] << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << q.x()
        << ',' << q.y() << ',' << q.z() << ',' << q.w() << '\n';
  }
  WriteFileAtomically(path, out.str());
}

}  // namespace sagat
