# Floor 2: one Bullet world per rollout (bodies, hollow containers, the friction-limited gripper,
# liquid particles, captured and restored states) and the liquid's bookkeeping: the spawn lattice
# and its constants, particle fates and how they are read (liquid.h).
# May include: common (Bullet in .cc files only).
sagat_add_module(physics
  SOURCES
    geometry.cc
    internal/grasp_constraints.cc
    liquid.cc
    mesh_solid.cc
    rest_pose.cc
    settings.cc
    shapes.cc
    world.cc
  PUBLIC_DEPS sagat::common
  PRIVATE_DEPS PkgConfig::BULLET)
# Bullet's inline headers trip GCC's flow analysis (btVector4 in btConvexHull), not our code.
target_compile_options(sagat_physics PRIVATE -Wno-maybe-uninitialized)
