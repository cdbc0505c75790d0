# A real arm beside the table: arm files, forward kinematics, and whether a hand path can be
# followed within the joint limits (orocos KDL, Debian's liborocos-kdl-dev). Floor 2.
# May include: common.
# Debian's orocos_kdl-config.cmake defines no imported target, so KDL comes through pkg-config.
pkg_check_modules(OROCOS_KDL REQUIRED IMPORTED_TARGET orocos-kdl)
sagat_add_module(kinematics
  SOURCES
    arm.cc
    arm_file.cc
    reach.cc
    internal/kdl_arm.cc
  PUBLIC_DEPS
    sagat::common
    Eigen3::Eigen
  PRIVATE_DEPS
    PkgConfig::OROCOS_KDL
    yaml-cpp)
