#pragma once
/// @file
/// Object descriptions (YAML) and the immutable models built from them.

#include <memory>
#include <string>

#include <Eigen/Core>

#include "common/pose.h"
#include "physics/geometry.h"
#include "physics/shapes.h"
#include "physics/world.h"

namespace sagat::scenarios {

/// An object file, as written. Value type.
struct ObjectSpec {
  std::string name;
  std::string description;
  std::string file;  ///< where it was read from ("" if built in code)
  enum class Shape { kCup, kMesh };
  Shape shape = Shape::kCup;
  physics::CupParams cup;          ///< for kCup
  std::string mesh_path;           ///< for kMesh: absolute, or relative to the object file
  double mesh_scale = 1.0;         ///< e.g. 0.01 for a mesh in centimetres
  Pose X_OM = Pose::Identity();    ///< the mesh's frame in the object frame
  double voxel = 3e-3;             ///< decomposition voxel for meshes (m)
  double density = 2000.0;         ///< kg/m³ of the solid (ceramic ≈ 2000–2400)
  double mass = 0;                 ///< kg; if > 0 the density is scaled to give this mass
  double friction = 0.8;
  double restitution = 0.05;
  Eigen::Vector3d color{0.15, 0.35, 0.8};  ///< RGB in [0, 1]
};

/// Reads an object file.
/// @throws InputError naming the file, the field and the value for anything malformed.
ObjectSpec LoadObjectSpec(const std::string& path);

/// An object ready for rollouts: its spec, geometry and mass properties. Immutable and shared
/// read-only across threads.
struct ObjectModel {
  ObjectSpec spec;
  physics::ObjectGeometry geometry;
  physics::RigidMassProperties mass;

  physics::RigidBodyDesc BodyDesc() const;
};

/// Builds the geometry (decomposing a mesh if needed) and integrates the mass properties.
/// @throws InputError naming the object file for a bad mesh or shape.
std::shared_ptr<const ObjectModel> BuildObjectModel(const ObjectSpec& spec);

/// LoadObjectSpec + BuildObjectModel.
std::shared_ptr<const ObjectModel> LoadObject(const std::string& path);

/// Parses CupParams from YAML fields (shared by object and task files).
namespace internal {
class Fields;
physics::CupParams ReadCupParams(const Fields& shape);
}  // namespace internal

}  // namespace sagat::scenarios
