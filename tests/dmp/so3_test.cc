#include "sagat/dmp/internal/so3.h"

#include <gtest/gtest.h>

namespace sagat::dmp::internal {
namespace {

TEST(So3, ExpAndLogAreInverse) {
  for (const double angle : {0.0, 1e-9, 1e-5, 0.04, 0.3, 2.0, 3.1}) {
    const Eigen::Vector3d v = angle * Eigen::Vector3d(1, -2, 0.5).normalized();
    const Eigen::Quaterniond q = ExpRotation(v);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15) << angle;
    EXPECT_TRUE(LogRotation(q).isApprox(v, 1e-12) || v.norm() < 1e-12) << angle;
    const Eigen::AngleAxisd reference(angle, Eigen::Vector3d(1, -2, 0.5).normalized());
    EXPECT_LT(q.angularDistance(Eigen::Quaterniond(reference)), 1e-14) << angle;
  }
}

TEST(So3, UnwrappedLogIsContinuousPastPi) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0, 0, 1);
  const Eigen::Quaterniond q = ExpRotation(4.0 * axis);  // w < 0
  EXPECT_TRUE(LogRotationUnwrapped(q).isApprox(4.0 * axis, 1e-12));
  EXPECT_TRUE(LogRotation(q).isApprox((4.0 - 2 * M_PI) * axis, 1e-12));
}

// φ̇ = J_l⁻¹(φ) ω must reproduce a rotation at constant world angular velocity ω.
TEST(So3, InverseLeftJacobianMatchesFiniteDifference) {
  const Eigen::Quaterniond q_ref(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()));
  const Eigen::Vector3d w(0.3, -0.8, 0.5);
  for (const double angle : {0.0, 0.01, 0.5, 2.5, 4.0}) {
    const Eigen::Vector3d phi = angle * Eigen::Vector3d(0.2, 0.9, -0.4).normalized();
    const double h = 1e-6;
    const Eigen::Quaterniond q = ExpRotation(phi) * q_ref;
    const Eigen::Quaterniond q_next = ExpRotation(h * w) * q;
    // the rotation vector of q_next in the same chart, continued from phi
    const Eigen::Vector3d phi_next = LogRotationUnwrapped(q_next * q_ref.conjugate());
    const Eigen::Vector3d rate = (phi_next - phi) / h;  // forward difference, O(h)
    EXPECT_TRUE(rate.isApprox(InverseLeftJacobianTimes(phi, w), 1e-5)) << angle;
    EXPECT_TRUE(LeftJacobianTimes(phi, InverseLeftJacobianTimes(phi, w)).isApprox(w, 1e-12));
  }
}

}  // namespace
}  // namespace sagat::dmp::internal
