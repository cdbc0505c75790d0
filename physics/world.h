#pragma once
/// @file
/// One Bullet world per rollout: table and floor, a target receptacle, one dynamic object, a
/// friction-limited parallel-jaw gripper and liquid particles. Public types are Eigen and sagat
/// only.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/common/pose.h"
#include "sagat/physics/geometry.h"
#include "sagat/physics/settings.h"

namespace sagat::physics {

/// A dynamic rigid object: boxes in its object frame O and its mass properties in O.
struct RigidBodyDesc {
  std::vector<BoxPiece> collision;
  RigidMassProperties mass;
  double friction = 0.8;  ///< Coulomb μ (Bullet multiplies the two bodies' values)
  double restitution = 0.05;
};

/// The parallel-jaw gripper. Its frame E has its origin at the grasp centre between the pads,
/// z the approach direction (from the palm towards the object), y the closing axis (pads at
/// ±y) and x = y × z.
///
/// Grasp model (friction-limited, never welded). The palm is kinematic and follows X_WE(t).
/// Each pad is a dynamic box on a slider along ±y, closed by a motor whose force saturates at
/// the grip force F; a rack-and-pinion row keeps the pads symmetric about the centre. The pads
/// are frictionless: they carry only the normal load. Friction lives in a palm–object joint
/// without a normal row whose limits follow the pads' normal impulse N of the previous step
/// (held over one-step dropouts by a ×0.85 decay):
///   |f_t| ≤ μ N (two tangential rows),  |τ_y| ≤ μ N r_t (torsion),  |τ_x|, |τ_z| ≤ μ N s,
/// with r_t the torsion radius and s half the current opening. Each row pulls back its error
/// with ERP 0.2; errors beyond 0.3 mm or 0.005 rad drag the anchor, and that drag is the slip.
/// With no contact N = 0 and the object falls.
struct GripperParams {
  double grip_force = 60.0;                    ///< F, the motor force limit per pad (N)
  double friction = 0.8;                       ///< μ between pads and object
  double max_opening = 0.09;                   ///< largest distance between the pad faces (m)
  double close_speed = 0.1;                    ///< closing speed of each pad (m/s)
  Eigen::Vector3d pad_size{0.02, 0.01, 0.02};  ///< pad box along x, y (thickness), z (m)
  double pad_mass = 0.2;                       ///< kg; lighter pads act like soft joints
  double torsion_radius = 0.005;               ///< r_t (m)
  double slip_distance = 0.3e-3;               ///< error beyond which the anchor is dragged (m)
  double slip_angle = 0.005;                   ///< rad
  double erp = 0.2;                            ///< error reduction per step of the friction rows
  /// The palm: a kinematic plate `palm_gap` behind the pads, spanning the largest opening with
  /// `palm_side_clearance` beyond each pad and `palm_overhang` beyond the pads' width.
  double palm_thickness = 0.02;        ///< m, along the approach axis
  double palm_gap = 0.015;             ///< m, from the pads' back to the palm's face
  double palm_overhang = 0.005;        ///< m, beyond the pads along x
  double palm_side_clearance = 0.004;  ///< m, beyond each fully open pad along y
  double palm_friction = 0.5;

  bool IsValid(std::string* error) const;

  /// The field list (common/fields.h).
  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("grip_force", self.grip_force);
    visit("friction", self.friction);
    visit("max_opening", self.max_opening);
    visit("close_speed", self.close_speed);
    visit("pad_size", self.pad_size);
    visit("pad_mass", self.pad_mass);
    visit("torsion_radius", self.torsion_radius);
    visit("slip_distance", self.slip_distance);
    visit("slip_angle", self.slip_angle);
    visit("erp", self.erp);
    visit("palm_thickness", self.palm_thickness);
    visit("palm_gap", self.palm_gap);
    visit("palm_overhang", self.palm_overhang);
    visit("palm_side_clearance", self.palm_side_clearance);
    visit("palm_friction", self.palm_friction);
  }
};

/// Liquid proxy particles: spheres with the density of water.
struct LiquidParams {
  double radius = 0.004;    ///< m
  double density = 1000.0;  ///< kg/m³
  double friction = 0.1;
  double restitution = 0.05;
  double linear_damping = 0.05;
  double angular_damping = 0.1;
  double rolling_friction = 0.0;
  /// Bullet deactivates a particle slower than both (m/s, rad/s) for its deactivation time.
  double linear_sleep_threshold = 0.02;
  double angular_sleep_threshold = 2.0;

  double particle_mass() const;
  bool IsValid(std::string* error) const;

  /// The field list (common/fields.h).
  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("radius", self.radius);
    visit("density", self.density);
    visit("friction", self.friction);
    visit("restitution", self.restitution);
    visit("linear_damping", self.linear_damping);
    visit("angular_damping", self.angular_damping);
    visit("rolling_friction", self.rolling_friction);
    visit("linear_sleep_threshold", self.linear_sleep_threshold);
    visit("angular_sleep_threshold", self.angular_sleep_threshold);
  }
};

/// What the grasp is doing after the last step.
struct GraspState {
  double normal_force = 0;   ///< N1 + N2 of the last step (N)
  double limit_force = 0;    ///< the held N the friction limits used (N)
  double opening = 0;        ///< distance between the pad faces (m)
  double slip_distance = 0;  ///< accumulated anchor drag (m)
  double slip_angle = 0;     ///< accumulated anchor drag (rad)
  bool in_contact = false;   ///< a pad touches the object
};

/// The dynamic state of one body as the engine holds it: the body frame (centre of mass,
/// principal axes) in the world, its velocities and its sleeping state. The values are the
/// engine's own numbers widened to double, so a restore is exact.
struct BodyState {
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();  ///< rad/s
  int activation_state = 1;                       ///< Bullet's ACTIVE_TAG, ISLAND_SLEEPING, ...
  double deactivation_time = 0;                   ///< s spent below the sleeping thresholds
};

/// The state of a world without a gripper (the object and the liquid), to start other worlds
/// from: see World::CaptureState() and World::RestoreState().
struct WorldState {
  int steps = 0;
  bool has_object = false;
  BodyState object;
  std::vector<BodyState> particles;
  std::vector<bool> frozen;  ///< per particle (retired ones carry their activation state)

  /// Particle positions (the centres), in insertion order.
  std::vector<Eigen::Vector3d> particle_positions() const;
};

/// Poses and sizes of the gripper's boxes, for pictures.
struct GripperGeometry {
  Pose X_W_palm;
  Eigen::Vector3d palm_half_extents;
  Pose X_W_pad[2];
  Eigen::Vector3d pad_half_extents;
};

/// The gripper's boxes for a hand pose and an opening (the distance between the pad faces,
/// m), laid out as World builds them: the pads at ±(opening + pad thickness)/2 along y_E, the
/// palm plate behind them along −z_E.
GripperGeometry CalcGripperGeometry(const GripperParams& gripper, const Pose& X_WE, double opening);

/// A Bullet world for one rollout. Owns every Bullet object. Not thread-safe: one world per
/// thread at a time; separate worlds may run concurrently, each with its own settings, the
/// contact breaking threshold included (InitializeBulletGlobals sets the one global they share).
/// Bodies must be added in a canonical order (static bodies, object, particles, gripper) for
/// reproducible results: the same calls in the same order with the same seed give bit-identical
/// states.
class World {
 public:
  /// @throws InputError if the settings are invalid.
  World(const PhysicsSettings& settings, uint64_t seed);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// A static box (the table, the floor), pose of its centre in the world.
  void AddStaticBox(const BoxPiece& box_W, double friction);
  /// A static body made of boxes in its own frame S placed at X_WS (the target receptacle).
  void AddStaticBody(const std::vector<BoxPiece>& collision, const Pose& X_WS, double friction);
  /// The dynamic object at X_WO. Only one object per world. @throws InputError on bad mass.
  void AddObject(const RigidBodyDesc& object, const Pose& X_WO);
  /// Liquid particles at the given world positions.
  void AddParticles(const std::vector<Eigen::Vector3d>& p_W, const LiquidParams& liquid);
  /// The gripper at X_WE with the pads `initial_opening` apart (m), closing from then on.
  /// @throws InputError on invalid parameters.
  void AddGripper(const GripperParams& gripper, const Pose& X_WE, double initial_opening);

  /// The object's and the particles' state and the step count. Needs a world without a gripper
  /// (a gripper's joints hold state that is not captured).
  WorldState CaptureState() const;
  /// Continues from a captured state: call on a world built like the captured one (the same
  /// static bodies, the object and as many particles, in the same order; add them where the
  /// state has them so that the broadphase starts from the right pairs) before adding the
  /// gripper. Contact caches start empty, so a restored world is not the captured one
  /// continued; every world restored from one state runs bit-identically.
  void RestoreState(const WorldState& state);

  /// Sets where the palm will be at the end of the next step (kinematic target).
  void SetGripperTarget(const Pose& X_WE);
  /// Advances one fixed step.
  void Step();

  double time() const;
  int num_steps() const;
  bool has_object() const;
  bool has_gripper() const;

  Pose object_pose() const;  ///< X_WO
  Eigen::Vector3d object_linear_velocity() const;
  /// Sets the object's linear velocity (m/s) and wakes it (e.g. to test instability handling).
  void SetObjectLinearVelocity(const Eigen::Vector3d& v_WO);
  Pose gripper_pose() const;  ///< X_WE
  GripperGeometry gripper_geometry() const;
  GraspState grasp_state() const;
  int num_particles() const;
  /// World positions of every particle, in insertion order. @param[out] p_W resized.
  void GetParticlePositions(std::vector<Eigen::Vector3d>* p_W) const;

  /// Takes particles below height z (m) out of the dynamics, where they stay: liquid on the
  /// floor has left the task and would otherwise roll on for metres. Returns how many.
  int RetireParticlesBelow(double z);

  /// World linear velocities of every particle, in insertion order. @param[out] v_W resized.
  void GetParticleVelocities(std::vector<Eigen::Vector3d>* v_W) const;

  /// Makes particle i static where it is (at rest, infinite mass): it still supports the
  /// particles that touch it but leaves the solver. For liquid at rest in a static receptacle.
  /// Irreversible; a no-op for a particle already frozen or retired.
  void FreezeParticle(int i);
  /// Number of frozen particles.
  int num_frozen_particles() const;

  /// False with a reason if any body is non-finite or faster than settings.max_speed.
  bool CheckStable(std::string* reason) const;

  /// Number of particles the solver still simulates (not asleep, not retired).
  int num_active_particles() const;

  /// Number of overlapping broadphase pairs (a cost diagnostic).
  int num_broadphase_pairs() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sagat::physics
