#include "sagat/physics/internal/grasp_constraints.h"

#include <cmath>

namespace sagat::physics::internal {
namespace {

// Rotation vector of a unit quaternion (axis × angle, angle in [0, π]).
btVector3 LogMap(btQuaternion q) {
  if (q.getW() < 0) q = -q;
  const btVector3 v(q.getX(), q.getY(), q.getZ());
  const btScalar s = v.length();
  if (s < btScalar(1e-9)) return 2 * v;
  return v * (2 * std::atan2(s, q.getW()) / s);
}

btQuaternion ExpMap(const btVector3& w) {
  const btScalar angle = w.length();
  if (angle < btScalar(1e-9)) return btQuaternion(w.x() / 2, w.y() / 2, w.z() / 2, 1).normalized();
  return btQuaternion(w / angle, angle);
}

// Clamps the length of v to at most `limit`; returns how much was removed.
btScalar Clamp(btVector3* v, btScalar limit) {
  const btScalar length = v->length();
  if (length <= limit) return 0;
  *v *= limit / length;
  return length - limit;
}

}  // namespace

FrictionGraspConstraint::FrictionGraspConstraint(btRigidBody& palm, btRigidBody& object,
                                                 const btVector3& p_P_centre, const btVector3& y_P,
                                                 const Params& params)
    : btTypedConstraint(D6_CONSTRAINT_TYPE, palm, object),
      params_(params),
      p_P_centre_(p_P_centre),
      y_P_(y_P.normalized()) {
  setJointFeedback(&feedback_);
  enableFeedback(true);
  feedback_.m_appliedForceBodyA.setZero();
  feedback_.m_appliedTorqueBodyA.setZero();
}

void FrictionGraspConstraint::PrepareStep(btScalar normal_impulse, btScalar half_opening,
                                          const btTransform& X_WP_start) {
  normal_impulse_ = normal_impulse;
  half_opening_ = half_opening;
  const btTransform& X_WB = getRigidBodyB().getCenterOfMassTransform();
  const btQuaternion q_WP = X_WP_start.getRotation();
  const btQuaternion q_WB = X_WB.getRotation();
  centre_W_ = X_WP_start * p_P_centre_;
  y_W_ = quatRotate(q_WP, y_P_);
  // the anchor is taken at first contact and then only dragged
  if (!anchored_) {
    if (normal_impulse <= 0) return;
    anchored_ = true;
    p_B_anchor_ = X_WB.invXform(centre_W_);
    q_PB_anchor_ = q_WP.inverse() * q_WB;
  }
  // without a normal load the joint is off, and nothing drags
  if (normal_impulse <= 0) return;
  // translation: the object's anchor point against the grasp centre, in the tangent plane
  anchor_W_ = X_WB * p_B_anchor_;
  btVector3 e = anchor_W_ - centre_W_;
  e -= y_W_ * e.dot(y_W_);
  btVector3 clamped = e;
  const btScalar dragged = Clamp(&clamped, params_.slip_distance);
  if (dragged > 0) {
    p_B_anchor_ = X_WB.invXform(anchor_W_ - (e - clamped));
    anchor_W_ = X_WB * p_B_anchor_;
    slip_distance_ += dragged;
  }
  error_linear_ = clamped;
  // rotation: the object's orientation against its anchored orientation in the palm
  const btQuaternion q_WB_anchor = q_WP * q_PB_anchor_;
  const btVector3 e_W = LogMap(q_WB * q_WB_anchor.inverse());
  btVector3 torsion = y_W_ * e_W.dot(y_W_);
  btVector3 tilt = e_W - torsion;
  const btScalar dragged_torsion = Clamp(&torsion, params_.slip_angle);
  const btScalar dragged_tilt = Clamp(&tilt, params_.slip_angle);
  error_angular_ = torsion + tilt;
  if (dragged_torsion > 0 || dragged_tilt > 0) {
    // new anchor with the clamped residual: q_WB = exp(e_c) q_WB_anchor'
    const btQuaternion q_WB_anchor_new = ExpMap(error_angular_).inverse() * q_WB;
    q_PB_anchor_ = (q_WP.inverse() * q_WB_anchor_new).normalized();
    slip_angle_ += dragged_torsion + dragged_tilt;
  }
  // tangential basis follows the previous friction force, so the limit is round, not square
  btVector3 f = feedback_.m_appliedForceBodyA;
  f -= y_W_ * f.dot(y_W_);
  if (f.length2() > btScalar(1e-12)) {
    t1_W_ = f.normalized();
  } else {
    t1_W_ = quatRotate(q_WP, btVector3(1, 0, 0));
    t1_W_ -= y_W_ * t1_W_.dot(y_W_);
    t1_W_.normalize();
  }
  t2_W_ = y_W_.cross(t1_W_);
}

void FrictionGraspConstraint::getInfo1(btConstraintInfo1* info) {
  const bool active = anchored_ && normal_impulse_ > 0;
  info->m_numConstraintRows = active ? 5 : 0;
  info->nub = active ? 0 : 5;
}

void FrictionGraspConstraint::getInfo2(btConstraintInfo2* info) {
  const btScalar k = info->fps * params_.erp;
  const btScalar mu_n = params_.friction * normal_impulse_;
  const btVector3 r_A = centre_W_ - getRigidBodyA().getCenterOfMassPosition();
  const btVector3 r_B = anchor_W_ - getRigidBodyB().getCenterOfMassPosition();
  const int skip = info->rowskip;
  auto set3 = [](btScalar* p, const btVector3& v) {
    p[0] = v.x();
    p[1] = v.y();
    p[2] = v.z();
  };
  int row = 0;
  // tangential rows at the grasp centre
  for (const btVector3& t : {t1_W_, t2_W_}) {
    set3(info->m_J1linearAxis + row * skip, t);
    set3(info->m_J1angularAxis + row * skip, r_A.cross(t));
    set3(info->m_J2linearAxis + row * skip, -t);
    set3(info->m_J2angularAxis + row * skip, -r_B.cross(t));
    info->m_constraintError[row * skip] = k * t.dot(error_linear_);
    info->m_lowerLimit[row * skip] = -mu_n;
    info->m_upperLimit[row * skip] = mu_n;
    ++row;
  }
  // torsion about the closing axis, tilt about the two tangential axes
  const btScalar limits[3] = {mu_n * params_.torsion_radius, mu_n * half_opening_,
                              mu_n * half_opening_};
  const btVector3 axes[3] = {y_W_, t1_W_, t2_W_};
  for (int a = 0; a < 3; ++a) {
    set3(info->m_J1angularAxis + row * skip, axes[a]);
    set3(info->m_J2angularAxis + row * skip, -axes[a]);
    info->m_constraintError[row * skip] = k * axes[a].dot(error_angular_);
    info->m_lowerLimit[row * skip] = -limits[a];
    info->m_upperLimit[row * skip] = limits[a];
    ++row;
  }
}

PadCouplingConstraint::PadCouplingConstraint(btRigidBody& pad1, btRigidBody& pad2,
                                             const btRigidBody& palm, const btVector3& p_P_centre,
                                             const btVector3& y_P, btScalar erp)
    : btTypedConstraint(D6_CONSTRAINT_TYPE, pad1, pad2),
      palm_(palm),
      p_P_centre_(p_P_centre),
      y_P_(y_P.normalized()),
      erp_(erp),
      X_WP_start_(palm.getCenterOfMassTransform()) {}

void PadCouplingConstraint::PrepareStep(const btTransform& X_WP_start) { X_WP_start_ = X_WP_start; }

void PadCouplingConstraint::getInfo1(btConstraintInfo1* info) {
  info->m_numConstraintRows = 1;
  info->nub = 5;
}

void PadCouplingConstraint::getInfo2(btConstraintInfo2* info) {
  const btVector3 y = quatRotate(X_WP_start_.getRotation(), y_P_);
  const btVector3 c = X_WP_start_ * p_P_centre_;
  const btVector3 p1 = getRigidBodyA().getCenterOfMassPosition();
  const btVector3 p2 = getRigidBodyB().getCenterOfMassPosition();
  const btScalar error = y.dot(p1 + p2 - 2 * c);
  // the palm is kinematic: its centre velocity enters as a known term
  const btVector3 v_c = palm_.getLinearVelocity() +
                        palm_.getAngularVelocity().cross(c - palm_.getCenterOfMassPosition());
  info->m_J1linearAxis[0] = y.x();
  info->m_J1linearAxis[1] = y.y();
  info->m_J1linearAxis[2] = y.z();
  info->m_J2linearAxis[0] = y.x();
  info->m_J2linearAxis[1] = y.y();
  info->m_J2linearAxis[2] = y.z();
  info->m_constraintError[0] = 2 * y.dot(v_c) - info->fps * erp_ * error;
}

}  // namespace sagat::physics::internal
