sagat_add_test(common/pose LIBS sagat::common)
sagat_add_test(common/trajectory LIBS sagat::common)
sagat_add_test(common/mesh LIBS sagat::common)
sagat_add_test(common/npy LIBS sagat::common)
