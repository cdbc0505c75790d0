# Floor 5, beside the experiments: analyses over rollouts, used by their commands. The
# pouring-spill analysis (spill.h): the liquid's fates over time, volumes, the pour's start and
# end, outflow, landing and rim exits, across candidates and a swept parameter, with its plots.
# May include: floors 1-4 (common, dmp, physics, rendering, plot, kinematics, batch, scenarios,
# assessment); not experiments/.
sagat_add_module(analysis
  SOURCES
    spill.cc
  PUBLIC_DEPS
    sagat::scenarios
    sagat::plot
    sagat::rendering
    sagat::dmp
    sagat::physics
    sagat::common
    Eigen3::Eigen
  PRIVATE_DEPS
    sagat::batch
    nlohmann_json::nlohmann_json)
