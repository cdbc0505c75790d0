# The `sagat` command. One source file per subcommand; main() only dispatches.
add_executable(sagat
  sagat.cc)
target_link_libraries(sagat PRIVATE sagat::common CLI11::CLI11 spdlog::spdlog)
sagat_set_warnings(sagat)
