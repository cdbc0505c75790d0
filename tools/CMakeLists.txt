# Floor 6: the `sagat` command. One source file per subcommand; main() only dispatches.
# May include: every module.
add_executable(sagat
  sagat.cc
  render_command.cc
  dmp_command.cc
  rollout_command.cc
  demo_command.cc
  objects_command.cc
  candidates_command.cc
  show_command.cc
  task_command.cc
  spill_command.cc
  learn_command.cc
  score_command.cc
  transfer_command.cc
  batch_command.cc
  bench_command.cc
  experiment_command.cc)
target_link_libraries(sagat PRIVATE sagat::analysis sagat::rendering sagat::plot sagat::kinematics sagat::common sagat::dmp sagat::scenarios sagat::assessment sagat::experiments sagat::batch CLI11::CLI11)
sagat_set_warnings(sagat)
install(TARGETS sagat RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
