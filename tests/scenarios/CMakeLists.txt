sagat_add_test(scenarios/camera_file LIBS sagat::scenarios sagat::rendering)
sagat_add_test(scenarios/rollout LIBS sagat::scenarios sagat::rendering)
sagat_add_test(scenarios/object LIBS sagat::scenarios)
