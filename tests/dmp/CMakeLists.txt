sagat_add_test(dmp/so3 LIBS sagat::dmp)
sagat_add_test(dmp/differentiator LIBS sagat::dmp)
sagat_add_test(dmp/discrete LIBS sagat::dmp)
