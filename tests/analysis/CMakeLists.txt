sagat_add_test(analysis/spill LIBS sagat::analysis sagat::rendering)
