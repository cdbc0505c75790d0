sagat_add_test(experiments/experiment LIBS sagat::experiments sagat::rendering nlohmann_json::nlohmann_json TIMEOUT 900 LABELS sanitizer_long)
target_compile_definitions(experiments_experiment_test PRIVATE SAGAT_BINARY="$<TARGET_FILE:sagat>")
add_dependencies(experiments_experiment_test sagat)
