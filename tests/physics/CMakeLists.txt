sagat_add_test(physics/settings LIBS sagat::physics)
sagat_add_test(physics/geometry LIBS sagat::physics)
sagat_add_test(physics/mesh_solid LIBS sagat::physics)
sagat_add_test(physics/world LIBS sagat::physics)
