sagat_add_module(common
  SOURCES
    atomic_file.cc
    checksum.cc
    error.cc
    mesh.cc
    pose.cc
    trajectory.cc
  PUBLIC_DEPS Eigen3::Eigen)
