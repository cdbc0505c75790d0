# Floor 1, used by every module: poses and trajectories, meshes (mesh.h, read through assimp;
# mesh_repair.h: welding, shells, boundary loops and consistent winding), whole files read in one
# piece and written atomically, checksums, error tiers, seeded RNG streams, the median
# (statistics.h), the version (common/version.h, generated from the project's VERSION), field lists (fields.h: equality and
# fingerprints over a struct's one list of fields), images as values (image.h), NumPy .npy/.npz
# arrays (npy.h, libzip privately) and pickled dicts of them (internal/pickle.h, a data-only
# pickle reader); in internal/, the enums' name tables (enum_names.h), the JSON and YAML field
# readers that name the file, the field and the value (their users link nlohmann_json or
# yaml-cpp) and the JSON archive of field lists.
# May include: no other module (Eigen; yaml-cpp, libzip and assimp privately).
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/sagat/common/version.h @ONLY)
sagat_add_module(common
  SOURCES
    atomic_file.cc
    checksum.cc
    error.cc
    internal/pickle.cc
    internal/yaml_fields.cc
    mesh.cc
    mesh_repair.cc
    npy.cc
    pose.cc
    read_file.cc
    trajectory.cc
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp PkgConfig::LIBZIP assimp::assimp)
target_include_directories(sagat_common PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
install(FILES ${PROJECT_BINARY_DIR}/generated/sagat/common/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sagat/common)
