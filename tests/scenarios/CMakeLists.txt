sagat_add_test(scenarios/camera_file LIBS sagat::scenarios sagat::rendering)
