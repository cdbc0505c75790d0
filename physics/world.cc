#include "sagat/physics/world.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <BulletCollision/CollisionDispatch/btSphereBoxCollisionAlgorithm.h>
#include <Eigen/Eigenvalues>

#include "sagat/common/error.h"
#include "sagat/physics/internal/grasp_constraints.h"

namespace sagat::physics {
namespace {

btVector3 ToBt(const Eigen::Vector3d& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}
Eigen::Vector3d FromBt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btTransform ToBt(const Pose& X) {
  const Eigen::Quaterniond q(X.rotation());
  return btTransform(
      btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())),
      ToBt(X.translation()));
}

Pose FromBt(const btTransform& X) {
  const btQuaternion q = X.getRotation();
  return MakePose(FromBt(X.getOrigin()), QuaternionFromXyzw(q.x(), q.y(), q.z(), q.w()));
}

// Pad bounding boxes are inflated so that manifolds against compounds are not dropped.
constexpr double kPadAabbInflation = 2e-3;
// Collision group of liquid particles. The kinematic palm ignores them: a particle caught
// between the palm (infinite mass) and a held wall is crushed out at non-physical speed.
constexpr int kParticleGroup = 1 << 6;

}  // namespace

GripperGeometry CalcGripperGeometry(const GripperParams& gripper, const Pose& X_WE,
                                    double opening) {
  GripperGeometry g;
  g.pad_half_extents = 0.5 * gripper.pad_size;
  const Eigen::Vector3d& pad_half = g.pad_half_extents;
  const double palm_half_thickness = 0.5 * gripper.palm_thickness;
  g.palm_half_extents = Eigen::Vector3d(
      pad_half.x() + gripper.palm_overhang,
      0.5 * gripper.max_opening + gripper.pad_size.y() + gripper.palm_side_clearance,
      palm_half_thickness);
  Pose X_EP = Pose::Identity();
  X_EP.translation() =
      Eigen::Vector3d(0, 0, -(pad_half.z() + gripper.palm_gap + palm_half_thickness));
  g.X_W_palm = X_WE * X_EP;
  for (int i = 0; i < 2; ++i) {
    Pose X_EPad = Pose::Identity();
    X_EPad.translation() =
        Eigen::Vector3d(0, (i == 0 ? 1 : -1) * (0.5 * opening + pad_half.y()), 0);
    g.X_W_pad[i] = X_WE * X_EPad;
  }
  return g;
}

bool GripperParams::IsValid(std::string* error) const {
  std::ostringstream s;
  if (!(grip_force > 0 && std::isfinite(grip_force)))
    s << "grip_force must be positive, got " << grip_force;
  else if (!(friction >= 0 && std::isfinite(friction)))
    s << "friction must be ≥ 0, got " << friction;
  else if (!(max_opening > 0 && max_opening < 0.5))
    s << "max_opening must be in (0, 0.5) m, got " << max_opening;
  else if (!(close_speed > 0))
    s << "close_speed must be positive, got " << close_speed;
  else if (!(pad_size.array() > 0).all())
    s << "pad_size must be positive";
  else if (!(pad_mass > 0))
    s << "pad_mass must be positive, got " << pad_mass;
  else if (!(torsion_radius >= 0))
    s << "torsion_radius must be ≥ 0, got " << torsion_radius;
  else if (!(slip_distance > 0) || !(slip_angle > 0))
    s << "slip thresholds must be positive";
  else if (!(erp > 0 && erp <= 1))
    s << "erp must be in (0, 1], got " << erp;
  else if (!(palm_thickness > 0) || !(palm_gap >= 0) || !(palm_overhang >= 0) ||
           !(palm_side_clearance >= 0))
    s << "the palm's thickness must be positive and its gap, overhang and clearance ≥ 0";
  else if (!(palm_friction >= 0 && std::isfinite(palm_friction)))
    s << "palm_friction must be ≥ 0, got " << palm_friction;
  if (error) *error = s.str();
  return s.str().empty();
}

double LiquidParams::particle_mass() const {
  return density * 4.0 / 3.0 * M_PI * radius * radius * radius;
}

bool LiquidParams::IsValid(std::string* error) const {
  std::ostringstream s;
  if (!(radius > 0.0005 && radius < 0.05))
    s << "radius must be in (0.5 mm, 5 cm), got " << radius;
  else if (!(density > 0 && std::isfinite(density)))
    s << "density must be positive, got " << density;
  else if (!(friction >= 0) || !(restitution >= 0 && restitution <= 1))
    s << "friction must be ≥ 0 and restitution in [0, 1]";
  else if (!(linear_damping >= 0 && linear_damping < 1) ||
           !(angular_damping >= 0 && angular_damping < 1))
    s << "damping must be in [0, 1)";
  else if (!(rolling_friction >= 0 && std::isfinite(rolling_friction)))
    s << "rolling_friction must be ≥ 0, got " << rolling_friction;
  else if (!(linear_sleep_threshold >= 0) || !(angular_sleep_threshold >= 0))
    s << "sleep thresholds must be ≥ 0";
  if (error) *error = s.str();
  return s.str().empty();
}

// Bullet reads the contact breaking threshold from a process-wide global
// (gContactBreakingThreshold) in two places that matter here: the threshold of each new contact
// manifold, and the margin of every body's bounding box. These two overrides use the world's own
// value instead, so worlds with different thresholds run side by side in one process (the
// arithmetic is Bullet's own, so a world with the default value steps bit for bit as before).
class ThresholdDispatcher : public btCollisionDispatcher {
 public:
  ThresholdDispatcher(btCollisionConfiguration* configuration, btScalar threshold)
      : btCollisionDispatcher(configuration), threshold_(threshold) {}
  btPersistentManifold* getNewManifold(const btCollisionObject* b0,
                                       const btCollisionObject* b1) override {
    btPersistentManifold* manifold = btCollisionDispatcher::getNewManifold(b0, b1);
    if (manifold != nullptr) manifold->setContactBreakingThreshold(threshold_);
    return manifold;
  }

 private:
  btScalar threshold_;
};

class ThresholdWorld : public btDiscreteDynamicsWorld {
 public:
  ThresholdWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase,
                 btConstraintSolver* solver, btCollisionConfiguration* configuration,
                 btScalar threshold)
      : btDiscreteDynamicsWorld(dispatcher, broadphase, solver, configuration),
        threshold_(threshold) {}

  // btCollisionWorld::updateAabbs and updateSingleAabb, with the world's threshold
  void updateAabbs() override {
    const btVector3 margin(threshold_, threshold_, threshold_);
    for (int i = 0; i < m_collisionObjects.size(); ++i) {
      btCollisionObject* body = m_collisionObjects[i];
      if (!m_forceUpdateAllAabbs && !body->isActive()) continue;
      btVector3 low, high;
      body->getCollisionShape()->getAabb(body->getWorldTransform(), low, high);
      low -= margin;
      high += margin;
      if (getDispatchInfo().m_useContinuous &&
          body->getInternalType() == btCollisionObject::CO_RIGID_BODY &&
          !body->isStaticOrKinematicObject()) {
        btVector3 low2, high2;
        body->getCollisionShape()->getAabb(body->getInterpolationWorldTransform(), low2, high2);
        low2 -= margin;
        high2 += margin;
        low.setMin(low2);
        high.setMax(high2);
      }
      if (body->isStaticObject() || (high - low).length2() < btScalar(1e12)) {
        m_broadphasePairCache->setAabb(body->getBroadphaseHandle(), low, high, m_dispatcher1);
      } else {
        body->setActivationState(DISABLE_SIMULATION);  // as Bullet does for an overflowing box
      }
    }
  }

 private:
  btScalar threshold_;
};

struct World::Impl {
  PhysicsSettings settings;
  // Bullet parts, destroyed in reverse order of creation
  std::unique_ptr<btDefaultCollisionConfiguration> configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btCollisionAlgorithmCreateFunc> sphere_box, box_sphere;
  std::unique_ptr<btAxisSweep3> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMotionState>> motion_states;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints;

  btRigidBody* object = nullptr;
  btTransform X_OB;  // object body (centre of mass, principal axes) in the object frame
  std::vector<btRigidBody*> particles;
  std::vector<bool> frozen;  // per particle
  int num_frozen = 0;

  // gripper
  GripperParams gripper;
  btRigidBody* palm = nullptr;
  btRigidBody* pads[2] = {nullptr, nullptr};
  btDefaultMotionState* palm_state = nullptr;
  internal::FrictionGraspConstraint* friction_joint = nullptr;
  internal::PadCouplingConstraint* coupling = nullptr;
  btVector3 palm_half_extents;
  btVector3 p_E_palm;  // centre of the palm box in E
  double held_normal_impulse = 0;
  double last_normal_impulse = 0;
  bool pad_contact = false;

  int steps = 0;

  btRigidBody* AddBody(std::unique_ptr<btCollisionShape> shape, double mass,
                       const btVector3& inertia, const btTransform& X, double friction) {
    std::unique_ptr<btMotionState> state;
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(mass), nullptr, shape.get(), inertia);
    info.m_startWorldTransform = X;
    info.m_friction = btScalar(friction);
    auto body = std::make_unique<btRigidBody>(info);
    btRigidBody* raw = body.get();
    shapes.push_back(std::move(shape));
    bodies.push_back(std::move(body));
    return raw;
  }

  std::unique_ptr<btCompoundShape> MakeCompound(const std::vector<BoxPiece>& boxes,
                                                const btTransform& X_shift) {
    auto compound = std::make_unique<btCompoundShape>(true, static_cast<int>(boxes.size()));
    for (const BoxPiece& piece : boxes) {
      auto box = std::make_unique<btBoxShape>(ToBt(piece.half_extents));
      box->setMargin(btScalar(settings.collision_margin));
      compound->addChildShape(X_shift * ToBt(piece.X_OB), box.get());
      shapes.push_back(std::move(box));
    }
    compound->setMargin(btScalar(settings.collision_margin));
    return compound;
  }

  // Sum of the normal impulses between a pad and the object over the last step.
  double PadNormalImpulse(bool* contact) const {
    double total = 0;
    *contact = false;
    const int n = dispatcher->getNumManifolds();
    for (int m = 0; m < n; ++m) {
      const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
      const btCollisionObject* a = manifold->getBody0();
      const btCollisionObject* b = manifold->getBody1();
      const bool pad_a = a == pads[0] || a == pads[1];
      const bool pad_b = b == pads[0] || b == pads[1];
      if (!((pad_a && b == object) || (pad_b && a == object))) continue;
      for (int p = 0; p < manifold->getNumContacts(); ++p) {
        const btManifoldPoint& point = manifold->getContactPoint(p);
        if (point.getDistance() <= btScalar(settings.contact_breaking_threshold)) {
          *contact = true;
          total += point.getAppliedImpulse();
        }
      }
    }
    return total;
  }

  double Opening() const {
    const btVector3 y = quatRotate(palm->getWorldTransform().getRotation(), btVector3(0, 1, 0));
    const double centre_distance =
        std::abs(y.dot(pads[0]->getCenterOfMassPosition() - pads[1]->getCenterOfMassPosition()));
    return centre_distance - gripper.pad_size.y();
  }
};

World::World(const PhysicsSettings& settings, uint64_t seed) : impl_(std::make_unique<Impl>()) {
  std::string error;
  if (!settings.IsValid(&error)) ThrowInputError("", "physics", error);
  InitializeBulletGlobals();
  Impl& m = *impl_;
  m.settings = settings;
  m.configuration = std::make_unique<btDefaultCollisionConfiguration>();
  const auto threshold = static_cast<btScalar>(settings.contact_breaking_threshold);
  m.dispatcher = std::make_unique<ThresholdDispatcher>(m.configuration.get(), threshold);
  // contact thresholds are absolute, not scaled by each shape's size
  m.dispatcher->setDispatcherFlags(
      m.dispatcher->getDispatcherFlags() &
      ~btCollisionDispatcher::CD_USE_RELATIVE_CONTACT_BREAKING_THRESHOLD);
  // exact sphere–box contacts (the default goes through GJK, which is off by mm at this scale)
  m.sphere_box = std::make_unique<btSphereBoxCollisionAlgorithm::CreateFunc>();
  m.box_sphere = std::make_unique<btSphereBoxCollisionAlgorithm::CreateFunc>();
  m.box_sphere->m_swapped = true;
  m.dispatcher->registerCollisionCreateFunc(SPHERE_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE,
                                            m.sphere_box.get());
  m.dispatcher->registerCollisionCreateFunc(BOX_SHAPE_PROXYTYPE, SPHERE_SHAPE_PROXYTYPE,
                                            m.box_sphere.get());
  const btScalar e = btScalar(settings.world_half_extent);
  m.broadphase = std::make_unique<btAxisSweep3>(btVector3(-e, -e, -e), btVector3(e, e, e), 16384);
  m.solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  m.solver->setRandSeed(static_cast<unsigned long>(seed & 0xffffffffu));
  m.world = std::make_unique<ThresholdWorld>(m.dispatcher.get(), m.broadphase.get(), m.solver.get(),
                                             m.configuration.get(), threshold);
  m.world->setGravity(btVector3(0, 0, btScalar(-settings.gravity)));
  m.world->getDispatchInfo().m_deterministicOverlappingPairs = true;
  btContactSolverInfo& info = m.world->getSolverInfo();
  info.m_numIterations = settings.solver_iterations;
  // Split impulses act only on penetrations deeper than 4 cm, which never occur here; the
  // extra pass over every contact cost ~2 % of a step and changed nothing (bit-identical pour)
  info.m_splitImpulse = false;

  // one friction direction is enough: the pads are frictionless and the grasp's friction
  // lives in its own joint; a second direction would cost a row per particle contact
}

World::~World() {
  Impl& m = *impl_;
  if (!m.world) return;
  for (auto it = m.constraints.rbegin(); it != m.constraints.rend(); ++it) {
    m.world->removeConstraint(it->get());
  }
  for (auto it = m.bodies.rbegin(); it != m.bodies.rend(); ++it)
    m.world->removeRigidBody(it->get());
}

void World::AddStaticBox(const BoxPiece& box_W, double friction) {
  Impl& m = *impl_;
  auto shape = std::make_unique<btBoxShape>(ToBt(box_W.half_extents));
  shape->setMargin(btScalar(m.settings.collision_margin));
  btRigidBody* body =
      m.AddBody(std::move(shape), 0, btVector3(0, 0, 0), ToBt(box_W.X_OB), friction);
  m.world->addRigidBody(body);
}

void World::AddStaticBody(const std::vector<BoxPiece>& collision, const Pose& X_WS,
                          double friction) {
  Impl& m = *impl_;
  auto compound = m.MakeCompound(collision, btTransform::getIdentity());
  btRigidBody* body = m.AddBody(std::move(compound), 0, btVector3(0, 0, 0), ToBt(X_WS), friction);
  m.world->addRigidBody(body);
}

void World::AddObject(const RigidBodyDesc& object, const Pose& X_WO) {
  Impl& m = *impl_;
  SAGAT_DEMAND(m.object == nullptr);
  const RigidMassProperties& mp = object.mass;
  if (!(mp.mass > 0) || !std::isfinite(mp.mass)) {
    std::ostringstream s;
    s << "mass must be positive, got " << mp.mass;
    ThrowInputError("", "mass", s.str());
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(mp.inertia_O);
  if (eig.eigenvalues().minCoeff() <= 0)
    ThrowInputError("", "inertia", "inertia must be positive definite");
  if (object.collision.empty())
    ThrowInputError("", "collision", "the object has no collision pieces");
  // body frame B: centre of mass with principal axes
  Eigen::Matrix3d R_OB = eig.eigenvectors();
  if (R_OB.determinant() < 0) R_OB.col(2) = -R_OB.col(2);
  Pose X_OB = Pose::Identity();
  X_OB.linear() = R_OB;
  X_OB.translation() = mp.com_O;
  m.X_OB = ToBt(X_OB);
  auto compound = m.MakeCompound(object.collision, m.X_OB.inverse());
  const Eigen::Vector3d inertia = eig.eigenvalues();
  btRigidBody* body =
      m.AddBody(std::move(compound), mp.mass, ToBt(inertia), ToBt(X_WO) * m.X_OB, object.friction);
  body->setRestitution(btScalar(object.restitution));
  body->setActivationState(DISABLE_DEACTIVATION);
  m.world->addRigidBody(body);
  m.object = body;
}

void World::AddParticles(const std::vector<Eigen::Vector3d>& p_W, const LiquidParams& liquid) {
  Impl& m = *impl_;
  std::string error;
  if (!liquid.IsValid(&error)) ThrowInputError("", "liquid", error);
  auto sphere = std::make_unique<btSphereShape>(btScalar(liquid.radius));
  btCollisionShape* shape = sphere.get();
  m.shapes.push_back(std::move(sphere));
  const double mass = liquid.particle_mass();
  const btScalar inertia = btScalar(0.4 * mass * liquid.radius * liquid.radius);
  for (const Eigen::Vector3d& p : p_W) {
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(mass), nullptr, shape,
                                                  btVector3(inertia, inertia, inertia));
    info.m_startWorldTransform = btTransform(btQuaternion::getIdentity(), ToBt(p));
    info.m_friction = btScalar(liquid.friction);
    info.m_restitution = btScalar(liquid.restitution);
    info.m_linearDamping = btScalar(liquid.linear_damping);
    info.m_angularDamping = btScalar(liquid.angular_damping);
    info.m_rollingFriction = btScalar(liquid.rolling_friction);
    info.m_linearSleepingThreshold = btScalar(liquid.linear_sleep_threshold);
    info.m_angularSleepingThreshold = btScalar(liquid.angular_sleep_threshold);
    auto body = std::make_unique<btRigidBody>(info);
    if (m.settings.particle_ccd) {
      // sweep fast particles so that they cannot tunnel through walls
      body->setCcdMotionThreshold(btScalar(liquid.radius));
      body->setCcdSweptSphereRadius(btScalar(0.9 * liquid.radius));
    }
    m.world->addRigidBody(body.get(), kParticleGroup, btBroadphaseProxy::AllFilter);
    m.particles.push_back(body.get());
    m.frozen.push_back(false);
    m.bodies.push_back(std::move(body));
  }
}

void World::AddGripper(const GripperParams& gripper, const Pose& X_WE, double initial_opening) {
  Impl& m = *impl_;
  SAGAT_DEMAND(m.palm == nullptr);
  std::string error;
  if (!gripper.IsValid(&error)) ThrowInputError("", "gripper", error);
  if (!(initial_opening > 0) || initial_opening > gripper.max_opening + 1e-9) {
    std::ostringstream s;
    s << "initial opening must be in (0, max_opening = " << gripper.max_opening << "] m, got "
      << initial_opening;
    ThrowInputError("", "width", s.str());
  }
  m.gripper = gripper;
  const btScalar margin = btScalar(m.settings.collision_margin);
  const Eigen::Vector3d pad_half = 0.5 * gripper.pad_size;
  // palm: a kinematic plate behind the pads, spanning the largest opening
  const GripperGeometry layout = CalcGripperGeometry(gripper, Pose::Identity(), initial_opening);
  m.palm_half_extents = ToBt(layout.palm_half_extents);
  m.p_E_palm = ToBt(layout.X_W_palm.translation());
  auto palm_shape = std::make_unique<btCompoundShape>(true, 1);
  auto palm_box = std::make_unique<btBoxShape>(m.palm_half_extents);
  palm_box->setMargin(margin);
  palm_shape->addChildShape(btTransform(btQuaternion::getIdentity(), m.p_E_palm), palm_box.get());
  palm_shape->setMargin(margin);
  m.shapes.push_back(std::move(palm_box));
  auto state = std::make_unique<btDefaultMotionState>(ToBt(X_WE));
  m.palm_state = state.get();
  btRigidBody::btRigidBodyConstructionInfo palm_info(0, state.get(), palm_shape.get());
  palm_info.m_friction = btScalar(gripper.palm_friction);
  auto palm = std::make_unique<btRigidBody>(palm_info);
  palm->setCollisionFlags(palm->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  palm->setActivationState(DISABLE_DEACTIVATION);
  m.palm = palm.get();
  m.shapes.push_back(std::move(palm_shape));
  m.motion_states.push_back(std::move(state));
  m.bodies.push_back(std::move(palm));
  m.world->addRigidBody(
      m.palm, btBroadphaseProxy::StaticFilter,
      btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter ^ kParticleGroup);

  // pads on sliders along ±y, frictionless
  const double pad_mass = gripper.pad_mass;
  const Eigen::Vector3d pad_inertia =
      pad_mass / 3.0 *
      Eigen::Vector3d(pad_half.y() * pad_half.y() + pad_half.z() * pad_half.z(),
                      pad_half.x() * pad_half.x() + pad_half.z() * pad_half.z(),
                      pad_half.x() * pad_half.x() + pad_half.y() * pad_half.y());
  const double offset = 0.5 * initial_opening + pad_half.y();
  const btTransform X_WE_bt = ToBt(X_WE);
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;
    auto shape =
        std::make_unique<internal::InflatedBoxShape>(ToBt(pad_half), btScalar(kPadAabbInflation));
    shape->setMargin(margin);
    const btTransform X_EPad(btQuaternion::getIdentity(), btVector3(0, btScalar(side * offset), 0));
    btRigidBody* pad =
        m.AddBody(std::move(shape), pad_mass, ToBt(pad_inertia), X_WE_bt * X_EPad, 0.0);
    pad->setActivationState(DISABLE_DEACTIVATION);
    m.world->addRigidBody(pad);
    m.pads[i] = pad;
    // slider frame: x along the pad's outward direction ±y
    const btQuaternion to_y(btVector3(0, 0, 1), btScalar(side > 0 ? M_PI_2 : -M_PI_2));
    const btTransform frame_in_palm(to_y, btVector3(0, 0, 0));
    const btTransform frame_in_pad(to_y, btVector3(0, 0, 0));
    auto slider =
        std::make_unique<btSliderConstraint>(*m.palm, *pad, frame_in_palm, frame_in_pad, true);
    slider->setLowerLinLimit(btScalar(pad_half.y()));
    slider->setUpperLinLimit(btScalar(0.5 * gripper.max_opening + pad_half.y()));
    slider->setLowerAngLimit(0);
    slider->setUpperAngLimit(0);
    slider->setPoweredLinMotor(true);
    slider->setTargetLinMotorVelocity(btScalar(-gripper.close_speed));
    slider->setMaxLinMotorForce(btScalar(gripper.grip_force));
    m.world->addConstraint(slider.get(), true);
    m.constraints.push_back(std::move(slider));
  }
  auto coupling = std::make_unique<internal::PadCouplingConstraint>(
      *m.pads[0], *m.pads[1], *m.palm, btVector3(0, 0, 0), btVector3(0, 1, 0),
      btScalar(gripper.erp));
  m.coupling = coupling.get();
  m.world->addConstraint(coupling.get(), true);
  m.constraints.push_back(std::move(coupling));
  if (m.object) {
    internal::FrictionGraspConstraint::Params params{
        btScalar(gripper.friction), btScalar(gripper.torsion_radius),
        btScalar(gripper.slip_distance), btScalar(gripper.slip_angle), btScalar(gripper.erp)};
    auto joint = std::make_unique<internal::FrictionGraspConstraint>(
        *m.palm, *m.object, btVector3(0, 0, 0), btVector3(0, 1, 0), params);
    m.friction_joint = joint.get();
    m.world->addConstraint(joint.get(), false);
    m.constraints.push_back(std::move(joint));
  }
}

void World::SetGripperTarget(const Pose& X_WE) {
  Impl& m = *impl_;
  SAGAT_DEMAND(m.palm != nullptr);
  m.palm_state->setWorldTransform(ToBt(X_WE));
}

void World::Step() {
  Impl& m = *impl_;
  const btScalar h = btScalar(m.settings.time_step);
  if (m.palm) {
    // the grasp's limits come from the previous step's normal impulse, held over dropouts
    bool contact = false;
    m.last_normal_impulse = m.PadNormalImpulse(&contact);
    m.pad_contact = contact;
    m.held_normal_impulse = std::max(m.last_normal_impulse, 0.85 * m.held_normal_impulse);
    if (m.held_normal_impulse < 1e-9) m.held_normal_impulse = 0;
    const btTransform X_WP_start = m.palm->getWorldTransform();
    if (m.friction_joint) {
      m.friction_joint->PrepareStep(btScalar(m.held_normal_impulse), btScalar(0.5 * m.Opening()),
                                    X_WP_start);
    }
    m.coupling->PrepareStep(X_WP_start);
  }
  const int substeps = m.world->stepSimulation(h, 1, h);
  SAGAT_DEMAND(substeps == 1);
  ++m.steps;
}

double World::time() const { return impl_->steps * impl_->settings.time_step; }
int World::num_steps() const { return impl_->steps; }
bool World::has_object() const { return impl_->object != nullptr; }
bool World::has_gripper() const { return impl_->palm != nullptr; }

Pose World::object_pose() const {
  SAGAT_DEMAND(impl_->object != nullptr);
  return FromBt(impl_->object->getWorldTransform() * impl_->X_OB.inverse());
}

Eigen::Vector3d World::object_linear_velocity() const {
  SAGAT_DEMAND(impl_->object != nullptr);
  return FromBt(impl_->object->getLinearVelocity());
}

void World::SetObjectLinearVelocity(const Eigen::Vector3d& v_WO) {
  SAGAT_DEMAND(impl_->object != nullptr);
  impl_->object->activate(true);
  impl_->object->setLinearVelocity(ToBt(v_WO));
}

Pose World::gripper_pose() const {
  SAGAT_DEMAND(impl_->palm != nullptr);
  return FromBt(impl_->palm->getWorldTransform());
}

GripperGeometry World::gripper_geometry() const {
  const Impl& m = *impl_;
  SAGAT_DEMAND(m.palm != nullptr);
  GripperGeometry g;
  g.X_W_palm =
      FromBt(m.palm->getWorldTransform() * btTransform(btQuaternion::getIdentity(), m.p_E_palm));
  g.palm_half_extents = FromBt(m.palm_half_extents);
  for (int i = 0; i < 2; ++i) g.X_W_pad[i] = FromBt(m.pads[i]->getWorldTransform());
  g.pad_half_extents = 0.5 * m.gripper.pad_size;
  return g;
}

GraspState World::grasp_state() const {
  const Impl& m = *impl_;
  GraspState s;
  if (!m.palm) return s;
  const double h = m.settings.time_step;
  s.normal_force = m.last_normal_impulse / h;
  s.limit_force = m.held_normal_impulse / h;
  s.opening = m.Opening();
  s.in_contact = m.pad_contact;
  if (m.friction_joint) {
    s.slip_distance = m.friction_joint->slip_distance();
    s.slip_angle = m.friction_joint->slip_angle();
  }
  return s;
}

int World::num_particles() const { return static_cast<int>(impl_->particles.size()); }

void World::GetParticlePositions(std::vector<Eigen::Vector3d>* p_W) const {
  const auto& particles = impl_->particles;
  p_W->resize(particles.size());
  for (size_t i = 0; i < particles.size(); ++i) {
    (*p_W)[i] = FromBt(particles[i]->getCenterOfMassPosition());
  }
}

void World::GetParticleVelocities(std::vector<Eigen::Vector3d>* v_W) const {
  const auto& particles = impl_->particles;
  v_W->resize(particles.size());
  for (size_t i = 0; i < particles.size(); ++i) {
    (*v_W)[i] = FromBt(particles[i]->getLinearVelocity());
  }
}

void World::FreezeParticle(int i) {
  Impl& m = *impl_;
  SAGAT_DEMAND(i >= 0 && i < static_cast<int>(m.particles.size()));
  btRigidBody* particle = m.particles[i];
  if (m.frozen[i] || particle->getActivationState() == DISABLE_SIMULATION) return;
  // re-added as a static body: static bodies neither pair with each other nor enter islands
  m.world->removeRigidBody(particle);
  particle->setLinearVelocity(btVector3(0, 0, 0));
  particle->setAngularVelocity(btVector3(0, 0, 0));
  particle->setMassProps(0, btVector3(0, 0, 0));
  particle->updateInertiaTensor();
  m.world->addRigidBody(particle, btBroadphaseProxy::StaticFilter,
                        btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
  m.frozen[i] = true;
  ++m.num_frozen;
}

int World::num_frozen_particles() const { return impl_->num_frozen; }

namespace {

BodyState CaptureBody(const btRigidBody& body) {
  BodyState s;
  const btTransform& X = body.getWorldTransform();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) s.R_WB(r, c) = X.getBasis()[r][c];
  }
  s.p_WB = FromBt(X.getOrigin());
  s.v_W = FromBt(body.getLinearVelocity());
  s.w_W = FromBt(body.getAngularVelocity());
  s.activation_state = body.getActivationState();
  s.deactivation_time = body.getDeactivationTime();
  return s;
}

void RestoreBody(const BodyState& s, btRigidBody* body) {
  btMatrix3x3 R;
  for (int r = 0; r < 3; ++r) {
    R[r].setValue(btScalar(s.R_WB(r, 0)), btScalar(s.R_WB(r, 1)), btScalar(s.R_WB(r, 2)));
  }
  const btTransform X(R, ToBt(s.p_WB));
  body->setWorldTransform(X);
  body->setInterpolationWorldTransform(X);
  body->setLinearVelocity(ToBt(s.v_W));
  body->setAngularVelocity(ToBt(s.w_W));
  body->setInterpolationLinearVelocity(ToBt(s.v_W));
  body->setInterpolationAngularVelocity(ToBt(s.w_W));
  body->forceActivationState(s.activation_state);
  body->setDeactivationTime(btScalar(s.deactivation_time));
}

}  // namespace

std::vector<Eigen::Vector3d> WorldState::particle_positions() const {
  std::vector<Eigen::Vector3d> p(particles.size());
  for (size_t i = 0; i < particles.size(); ++i) p[i] = particles[i].p_WB;
  return p;
}

WorldState World::CaptureState() const {
  const Impl& m = *impl_;
  SAGAT_DEMAND(m.palm == nullptr);
  WorldState s;
  s.steps = m.steps;
  s.has_object = m.object != nullptr;
  if (m.object) s.object = CaptureBody(*m.object);
  s.particles.reserve(m.particles.size());
  for (const btRigidBody* particle : m.particles) s.particles.push_back(CaptureBody(*particle));
  s.frozen = m.frozen;
  return s;
}

void World::RestoreState(const WorldState& state) {
  Impl& m = *impl_;
  SAGAT_DEMAND(m.palm == nullptr && m.steps == 0);
  SAGAT_DEMAND(state.has_object == (m.object != nullptr));
  SAGAT_DEMAND(state.particles.size() == m.particles.size() &&
               state.frozen.size() == m.particles.size());
  m.steps = state.steps;
  if (m.object) RestoreBody(state.object, m.object);
  for (size_t i = 0; i < m.particles.size(); ++i) {
    RestoreBody(state.particles[i], m.particles[i]);
    if (state.frozen[i]) FreezeParticle(static_cast<int>(i));
  }
  // the broadphase follows the restored poses before the first step
  m.world->updateAabbs();
}

int World::RetireParticlesBelow(double z) {
  int count = 0;
  for (size_t i = 0; i < impl_->particles.size(); ++i) {
    btRigidBody* particle = impl_->particles[i];
    if (impl_->frozen[i] || particle->getActivationState() == DISABLE_SIMULATION) continue;
    if (particle->getCenterOfMassPosition().z() >= z) continue;
    particle->setLinearVelocity(btVector3(0, 0, 0));
    particle->setAngularVelocity(btVector3(0, 0, 0));
    particle->forceActivationState(DISABLE_SIMULATION);
    ++count;
  }
  return count;
}

bool World::CheckStable(std::string* reason) const {
  const Impl& m = *impl_;
  const double limit2 = m.settings.max_speed * m.settings.max_speed;
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    const btRigidBody* body = m.bodies[i].get();
    const btVector3& p = body->getCenterOfMassPosition();
    const btVector3& v = body->getLinearVelocity();
    const bool finite = std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()) &&
                        std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
    const bool outside =
        finite && p.absolute()[p.absolute().maxAxis()] > m.settings.world_half_extent;
    if (!finite || v.length2() > limit2 || outside) {
      if (reason) {
        std::ostringstream s;
        s << (body == m.object ? "object"
              : body == m.palm ? "palm"
                               : "body " + std::to_string(i))
          << (finite ? " exceeded the speed or world bounds" : " has a non-finite state")
          << " at t = " << time() << " s (position " << p.x() << ", " << p.y() << ", " << p.z()
          << " m; speed " << v.length() << " m/s)";
        *reason = s.str();
      }
      return false;
    }
  }
  return true;
}

int World::num_active_particles() const {
  int count = 0;
  for (const btRigidBody* particle : impl_->particles) {
    const int state = particle->getActivationState();
    count += state == ACTIVE_TAG || state == WANTS_DEACTIVATION || state == DISABLE_DEACTIVATION;
  }
  return count;
}

int World::num_broadphase_pairs() const {
  return impl_->broadphase->getOverlappingPairCache()->getNumOverlappingPairs();
}

}  // namespace sagat::physics
