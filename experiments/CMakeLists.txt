# Floor 5: the paper's evaluation in simulation (configuration, runner, report).
# May include: floors 1-4; not analysis/ (its neighbour on this floor).
sagat_add_module(experiments
  SOURCES
    config.cc
    plots.cc
    report.cc
    runner.cc
  PUBLIC_DEPS
    sagat::assessment
    sagat::scenarios
    sagat::common
    Eigen3::Eigen
  PRIVATE_DEPS
    sagat::batch
    sagat::plot
    sagat::rendering
    nlohmann_json::nlohmann_json
    yaml-cpp)
