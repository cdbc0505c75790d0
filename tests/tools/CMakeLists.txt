sagat_add_test(tools/cli LIBS sagat::common)
target_compile_definitions(tools_cli_test PRIVATE SAGAT_BINARY="$<TARGET_FILE:sagat>")
add_dependencies(tools_cli_test sagat)
