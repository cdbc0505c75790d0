sagat_add_test(batch/pool LIBS sagat::batch sagat::physics nlohmann_json::nlohmann_json)
sagat_add_test(batch/results_file LIBS sagat::batch nlohmann_json::nlohmann_json)
sagat_add_test(batch/progress LIBS sagat::batch)
sagat_add_test(batch/shard LIBS sagat::batch)
