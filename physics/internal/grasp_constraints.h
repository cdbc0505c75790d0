#pragma once
// Bullet constraints of the friction-limited grasp (see GripperParams in physics/world.h).
// Internal: Bullet types.

#include <btBulletDynamicsCommon.h>

namespace sagat::physics::internal {

// Palm–object friction joint without a normal row. A = palm (kinematic), B = object.
class FrictionGraspConstraint : public btTypedConstraint {
 public:
  struct Params {
    btScalar friction;
    btScalar torsion_radius;
    btScalar slip_distance;
    btScalar slip_angle;
    btScalar erp;
  };
  // p_P_centre: the grasp centre in the palm frame; y_P: the closing axis in the palm frame.
  FrictionGraspConstraint(btRigidBody& palm, btRigidBody& object, const btVector3& p_P_centre,
                          const btVector3& y_P, const Params& params);

  // Sets the state for the next step: the held normal impulse (N·s), half the opening (m) and
  // the palm's start-of-step pose. Drags the anchor when the errors exceed the slip limits.
  void PrepareStep(btScalar normal_impulse, btScalar half_opening, const btTransform& X_WP_start);

  void getInfo1(btConstraintInfo1* info) override;
  void getInfo2(btConstraintInfo2* info) override;
  void setParam(int, btScalar, int) override {}
  btScalar getParam(int, int) const override { return 0; }

  btScalar slip_distance() const { return slip_distance_; }
  btScalar slip_angle() const { return slip_angle_; }
  bool anchored() const { return anchored_; }

 private:
  Params params_;
  btVector3 p_P_centre_, y_P_;
  btJointFeedback feedback_;
  btScalar normal_impulse_ = 0, half_opening_ = 0;
  bool anchored_ = false;
  btVector3 p_B_anchor_;      // material point of the object at the grasp centre
  btQuaternion q_PB_anchor_;  // object orientation in the palm frame
  // errors and axes of the coming step, world frame
  btVector3 centre_W_, anchor_W_, error_linear_, error_angular_, y_W_, t1_W_, t2_W_;
  btScalar slip_distance_ = 0, slip_angle_ = 0;
};

// One row that keeps the pads symmetric about the palm centre: y·(p1 + p2 − 2c) = 0.
class PadCouplingConstraint : public btTypedConstraint {
 public:
  PadCouplingConstraint(btRigidBody& pad1, btRigidBody& pad2, const btRigidBody& palm,
                        const btVector3& p_P_centre, const btVector3& y_P, btScalar erp);
  void PrepareStep(const btTransform& X_WP_start);
  void getInfo1(btConstraintInfo1* info) override;
  void getInfo2(btConstraintInfo2* info) override;
  void setParam(int, btScalar, int) override {}
  btScalar getParam(int, int) const override { return 0; }

 private:
  const btRigidBody& palm_;
  btVector3 p_P_centre_, y_P_;
  btScalar erp_;
  btTransform X_WP_start_;
};

// A box whose bounding box is inflated, so that a compound's child manifolds are not dropped
// when the boxes touch exactly along an axis-aligned face.
class InflatedBoxShape : public btBoxShape {
 public:
  InflatedBoxShape(const btVector3& half_extents, btScalar inflation)
      : btBoxShape(half_extents), inflation_(inflation) {}
  void getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const override {
    btBoxShape::getAabb(t, aabb_min, aabb_max);
    aabb_min -= btVector3(inflation_, inflation_, inflation_);
    aabb_max += btVector3(inflation_, inflation_, inflation_);
  }

 private:
  btScalar inflation_;
};

}  // namespace sagat::physics::internal
