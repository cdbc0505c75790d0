#pragma once
/// @file
/// Object descriptions (YAML) and the immutable models built from them.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/common/mesh_repair.h"
#include "sagat/common/pose.h"
#include "sagat/physics/geometry.h"
#include "sagat/physics/rest_pose.h"
#include "sagat/physics/shapes.h"
#include "sagat/physics/world.h"

namespace sagat::internal {
class YamlFields;  // common/internal/yaml_fields.h
}  // namespace sagat::internal

namespace sagat::scenarios {

/// The tasks an object file can name regions for.
inline const std::vector<std::string>& KnownTasks() {
  static const std::vector<std::string> tasks = {"pour", "shake", "handover"};
  return tasks;
}

/// An oriented box in the object frame: centre and axes X_OB, half extents (m). The grasp
/// affordance region G* of a task is one, the one type of G* in sagat: candidates are pruned
/// to it here (PruneToRegion, candidates.h) and assessment's one-shot ordering measures grasps
/// in its frame (one_shot.h). Value type.
struct OrientedBox {
  Pose X_OB = Pose::Identity();
  Eigen::Vector3d half_size{0.02, 0.02, 0.02};  ///< m, each > 0

  /// True if p_O lies inside (boundary included).
  bool Contains(const Eigen::Vector3d& p_O) const;
  /// Whether the half sizes are positive and finite and X_OB is finite. Nullable: error.
  bool IsValid(std::string* error) const;
};

/// A named semantic part of an object (body, handle, opening, bowl, stem, neck, spout...): a
/// box or a cylinder in the object frame. Parts label the object for pictures and name the
/// action region of a task; they do not take part in the physics. Value type.
struct ObjectPart {
  enum class Kind { kBox, kCylinder };
  std::string name;
  Kind kind = Kind::kBox;
  Pose X_OP = Pose::Identity();  ///< centre and axes; a cylinder's axis is z_P
  /// Box: half extents along x_P, y_P, z_P. Cylinder: (radius, radius, half height).
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();

  /// True if p_O lies inside the part grown by `margin` (m) on every side.
  bool Contains(const Eigen::Vector3d& p_O, double margin = 0) const;
  /// Volume (m³).
  double CalcVolume() const;
  /// The part's axis-aligned bounding box in O.
  Eigen::AlignedBox3d CalcBounds() const;
};

/// An object file, as written. Value type.
struct ObjectSpec {
  std::string name;
  std::string description;
  std::string file;  ///< where it was read from ("" if built in code)
  enum class Shape { kCup, kMesh };
  Shape shape = Shape::kCup;
  physics::CupParams cup;   ///< for kCup
  std::string mesh_path;    ///< for kMesh: absolute, or relative to the object file
  std::string mesh_node;    ///< for kMesh: one node of the file's scene ("" = all)
  double mesh_scale = 1.0;  ///< e.g. 0.01 for a mesh in centimetres
  /// How the mesh is put in the object frame: stood on its rest (FindRestPose), or by X_OM.
  enum class MeshPlace { kRest, kPose };
  MeshPlace mesh_place = MeshPlace::kPose;
  Pose X_OM = Pose::Identity();  ///< the mesh's frame in the object frame (set when built)
  double voxel = 3e-3;           ///< decomposition voxel for meshes (m)
  double density = 2000.0;       ///< kg/m³ of the solid (ceramic ≈ 2000–2400)
  double mass = 0;               ///< kg; if > 0 the density is scaled to give this mass
  double friction = 0.8;
  double restitution = 0.05;
  Eigen::Vector3d color{0.15, 0.35, 0.8};  ///< RGB in [0, 1]
  /// Semantic parts. From the file's `parts:` list, or, for procedural shapes without one,
  /// derived from the CupParams (DeriveCupParts()).
  std::vector<ObjectPart> parts;
  bool parts_derived = false;  ///< true when the parts came from DeriveCupParts()
  /// The action-region part per task (task name → part name), e.g. pour → opening. For
  /// handover it is the part the receiver takes (the handle, or the body when there is none).
  std::map<std::string, std::string> action_region;
  /// The grasp affordance region G* per task (task name → oriented box in O).
  std::map<std::string, OrientedBox> grasp_region;

  /// The part called `name`, or nullptr. Nullable result.
  const ObjectPart* FindPart(const std::string& name) const;
  /// The action-region part of `task`. @throws InputError naming the object file if the task
  /// has none.
  const ObjectPart& ActionRegionPart(const std::string& task) const;
  /// G* of `task`. @throws InputError naming the object file if the task has none.
  const OrientedBox& GraspRegion(const std::string& task) const;
};

/// Parts of a procedural cup, from its parameters (object frame O, z up, handle along +x):
/// `body` (a cylinder from the base to the rim at the larger radius; `bowl` for a spoon),
/// `opening` (a disc of the inner rim radius, 1 cm thick, centred 2 mm below the mouth),
/// `handle` (the box around a handle's bars, or a spoon's bar), `stem` (stem and foot),
/// `neck` (shoulder and neck of a bottle) and `spout`.
std::vector<ObjectPart> DeriveCupParts(const physics::CupParams& cup);

/// Default action regions of an object with these parts: pour → opening, shake → body (or
/// bowl), handover → handle when there is one, else body (or bowl). Only parts that exist
/// are named.
std::map<std::string, std::string> DeriveActionRegions(const std::vector<ObjectPart>& parts);

/// Handover on an object without a handle: the robot holds the top band of the object (G*, the
/// top kHandoverBandFraction of its height, at least kMinHandoverBand) and the receiver takes
/// the body below it, up to kReceiverGap below G* (the pads reach ≈ 1.4 cm past a grasp
/// centre, plus the criterion's 1 cm clearance). An object whose body leaves less than
/// kMinReceiverHeight for the receiver has no handover G*.
inline constexpr double kHandoverBandFraction = 0.2;
inline constexpr double kMinHandoverBand = 0.015;   ///< m
inline constexpr double kReceiverGap = 0.025;       ///< m
inline constexpr double kMinReceiverHeight = 0.02;  ///< m

/// Default G* per task, from the parts: pour and shake → the handle grown by 1 cm when there
/// is one, else the whole body grown by 1 cm; handover → the side of the body away from the
/// handle (x_O ≤ 0.3 r) when there is a handle (the receiver takes it), else the top band of
/// the object (rim, or neck) when the body below leaves the receiver room (see above), else
/// none. @throws InputError if there is neither a body nor a bowl.
std::map<std::string, OrientedBox> DeriveGraspRegions(const std::vector<ObjectPart>& parts,
                                                      const std::string& what);

/// Parts found on a mesh's solid (a grid of kPartCell or 1/80 of its size): a `body` cylinder
/// round the cavity's axis (or the solid's), as wide as the widest ring of solid that covers
/// most directions round it; an `opening` disc across the cavity's top; and a `handle` box
/// round the largest connected piece of solid outside the body, if it has kMinHandleCells and
/// kMinHandleFraction of the solid's cells. A mesh placed by its rest without parts in its file
/// is turned about the body's axis so that the handle points along +x, the axis at the origin.
struct MeshParts {
  std::vector<ObjectPart> parts;
  Eigen::Vector2d axis = Eigen::Vector2d::Zero();  ///< the body's axis (x, y) in O
  bool has_handle = false;
  double handle_azimuth = 0;  ///< rad: the handle's direction round the axis, from +x
};
inline constexpr double kPartCell = 2e-3;  ///< m
inline constexpr int kMinHandleCells = 8;
inline constexpr double kMinHandleFraction = 0.02;
MeshParts FindMeshParts(const physics::ObjectGeometry& geometry);

/// Reads an object file.
/// @throws InputError naming the file, the field and the value for anything malformed.
ObjectSpec LoadObjectSpec(const std::string& path);

/// An object ready for rollouts: its spec, geometry and mass properties. Immutable and shared
/// read-only across threads.
struct ObjectModel {
  ObjectSpec spec;
  physics::ObjectGeometry geometry;
  physics::RigidMassProperties mass;
  MeshDiagnosis mesh_diagnosis;  ///< for a mesh object: what its mesh needed
  physics::RestPose rest;        ///< for a mesh placed by its rest: how it rests

  physics::RigidBodyDesc BodyDesc() const;
};

/// The largest object sagat builds (m, its longest side): kitchenware is well under it.
inline constexpr double kMaxObjectSize = 1.0;

/// Builds the geometry (decomposing a mesh if needed) and integrates the mass properties.
/// @throws InputError naming the file if the object is larger than kMaxObjectSize.
/// @throws InputError naming the object file for a bad mesh or shape.
std::shared_ptr<const ObjectModel> BuildObjectModel(const ObjectSpec& spec);

/// LoadObjectSpec + BuildObjectModel.
std::shared_ptr<const ObjectModel> LoadObject(const std::string& path);

/// Parses CupParams from YAML fields (shared by object and task files).
namespace internal {
physics::CupParams ReadCupParams(const ::sagat::internal::YamlFields& shape);
}  // namespace internal

}  // namespace sagat::scenarios
