#include "sagat/common/trajectory.h"

#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "sagat/common/error.h"

namespace sagat {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadTrajectoryCsv(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Trajectory, ReadsAndSamplesWithSlerp) {
  const std::string path = WriteTemp("ok.csv",
                                     "t,x,y,z,qx,qy,qz,qw\n"
                                     "0,0,0,0,0,0,0,1\n"
                                     "1,1,0,0,0,0,0.7071067811865476,0.7071067811865476\n");
  const PoseTrajectory trajectory = ReadTrajectoryCsv(path);
  ASSERT_EQ(trajectory.size(), 2u);
  const Pose mid = trajectory.Sample(0.5);
  EXPECT_NEAR(mid.translation().x(), 0.5, 1e-12);
  const Eigen::AngleAxisd aa(mid.rotation());
  EXPECT_NEAR(aa.angle(), M_PI / 4, 1e-12);
  // clamped outside the range
  EXPECT_NEAR(trajectory.Sample(5).translation().x(), 1.0, 1e-12);
}

TEST(Trajectory, KeepsQuaternionSignContinuous) {
  const std::string path = WriteTemp("sign.csv",
                                     "0,0,0,0,0,0,0,1\n"
                                     "1,0,0,0,0,0,0,-1\n");
  const PoseTrajectory trajectory = ReadTrajectoryCsv(path);
  EXPECT_TRUE(trajectory.Sample(0.5).linear().isIdentity(1e-12));
}

TEST(Trajectory, RoundTripIsExact) {
  std::vector<double> times{0.0, 0.1, 0.25};
  std::vector<Pose> poses;
  for (int i = 0; i < 3; ++i) {
    poses.push_back(MakePose(
        Eigen::Vector3d(0.1 * i, 1.0 / 3.0, -0.2),
        Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(1, 2, 3).normalized()))));
  }
  const PoseTrajectory original(times, poses);
  const std::string path = ::testing::TempDir() + "roundtrip.csv";
  WriteTrajectoryCsv(path, original);
  const PoseTrajectory read = ReadTrajectoryCsv(path);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(read.times()[i], original.times()[i]);
    EXPECT_TRUE(read.poses()[i].isApprox(original.poses()[i], 1e-15));
  }
}

TEST(Trajectory, BadInputNamesFileLineAndField) {
  EXPECT_NE(ErrorOf(WriteTemp("ragged.csv", "0,0,0,0,0,0,0,1\n1,0,0\n")).find("ragged.csv:2"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WriteTemp("word.csv", "0,0,0,0,0,0,0,1\n1,a,0,0,0,0,0,1\n")).find("field 'x'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WriteTemp("nan.csv", "0,0,0,0,0,0,0,1\n1,0,nan,0,0,0,0,1\n")).find("field 'y'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WriteTemp("dup.csv", "0,0,0,0,0,0,0,1\n0,0,0,0,0,0,0,1\n")).find("field 't'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WriteTemp("back.csv", "1,0,0,0,0,0,0,1\n0.5,0,0,0,0,0,0,1\n"))
                .find("does not increase"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf(WriteTemp("zeroq.csv", "0,0,0,0,0,0,0,1\n1,0,0,0,0,0,0,0\n")).find("zeroq.csv:2"),
      std::string::npos);
  EXPECT_NE(ErrorOf(WriteTemp("one.csv", "0,0,0,0,0,0,0,1\n")).find("at least 2"),
            std::string::npos);
  EXPECT_NE(ErrorOf(::testing::TempDir() + "missing.csv").find("cannot open"), std::string::npos);
}

TEST(Trajectory, ReadsColumnsByHeaderNamesInAnyOrder) {
  const PoseTrajectory canonical = ReadTrajectoryCsv(WriteTemp("canonical.csv",
                                                               "t,x,y,z,qx,qy,qz,qw\n"
                                                               "0,0.1,0.2,0.3,0,0,0,1\n"
                                                               "1,0.4,0.5,0.6,0,0.6,0,0.8\n"));
  const PoseTrajectory qw_first = ReadTrajectoryCsv(WriteTemp("qw_first.csv",
                                                              "qw, qx, qy, qz, z, y, x, t\n"
                                                              "1,0,0,0,0.3,0.2,0.1,0\n"
                                                              "0.8,0,0.6,0,0.6,0.5,0.4,1\n"));
  ASSERT_EQ(qw_first.size(), canonical.size());
  for (size_t i = 0; i < canonical.size(); ++i) {
    EXPECT_EQ(qw_first.times()[i], canonical.times()[i]);
    EXPECT_TRUE(qw_first.poses()[i].isApprox(canonical.poses()[i], 1e-15)) << "row " << i;
  }
  EXPECT_NEAR(qw_first.poses()[1].translation().x(), 0.4, 1e-15);
}

TEST(Trajectory, RefusesHeaderThatIsNotThePoseColumns) {
  const std::string rows = "0,0,0,0,0,0,0,1\n1,0,0,0,0,0,0,1\n";
  for (const std::string header : {"t,x,y,z,qx,qy,qz,w", "t,x,y,z,qx,qy,qz", "t,x,x,z,qx,qy,qz,qw",
                                   "time,x,y,z,qx,qy,qz,qw", "t,x,y,z,qx,qy,qz,qw,extra"}) {
    const std::string error = ErrorOf(WriteTemp("bad_header.csv", header + "\n" + rows));
    EXPECT_NE(error.find("bad_header.csv:1"), std::string::npos) << error;
    EXPECT_NE(error.find("'" + header + "'"), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace sagat
