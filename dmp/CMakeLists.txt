# Floor 2: task policies: DMPs fitted to one demonstration, integrated with SUNDIALS CVODE.
# May include: common.
sagat_add_module(dmp
  SOURCES
    dmp_policy.cc
    fit.cc
    generate.cc
    policy_io.cc
    internal/cvode_integrator.cc
    internal/differentiator.cc
  PUBLIC_DEPS
    sagat::common
    Eigen3::Eigen
  PRIVATE_DEPS
    SUNDIALS::cvode
    SUNDIALS::nvecserial
    SUNDIALS::sunnonlinsolfixedpoint
    SUNDIALS::sunnonlinsolnewton
    SUNDIALS::sunlinsoldense
    SUNDIALS::sunmatrixdense
    nlohmann_json::nlohmann_json)
