# The `sagat` command. One source file per subcommand; main() only dispatches.
add_executable(sagat
  sagat.cc
  render_command.cc
  dmp_command.cc
  rollout_command.cc
  demo_command.cc
  task_command.cc)
target_link_libraries(sagat PRIVATE sagat::rendering sagat::common sagat::dmp sagat::scenarios CLI11::CLI11 spdlog::spdlog)
sagat_set_warnings(sagat)
