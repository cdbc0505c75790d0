# Floor 4: self-assessment: outcomes, KL confidence, δ, the task-affordance library, one-shot
# ordering and Algorithm 1; forward simulation of candidates for scoring; batch jobs.
# May include: floors 1-3.
find_package(OpenSSL REQUIRED)  # SHA-256 for the library checksum (libssl-dev)
if(NOT TARGET OpenSSL::Crypto)
  message(FATAL_ERROR "assessment: OpenSSL::Crypto not found (install libssl-dev)")
endif()
# static library: the private dependency is linked by every consumer, in other directories too
set_target_properties(OpenSSL::Crypto PROPERTIES IMPORTED_GLOBAL TRUE)

sagat_add_module(assessment
  SOURCES
    batch_jobs.cc
    divergence.cc
    learning.cc
    library.cc
    one_shot.cc
    scoring.cc
    outcome.cc
    threshold.cc
    transfer_decision.cc
    threshold_plot.cc
    transfer.cc
    internal/sha256.cc
  PUBLIC_DEPS
    sagat::scenarios
    sagat::dmp
    sagat::rendering
    sagat::common
    sagat::batch
    Eigen3::Eigen
  PRIVATE_DEPS
    sagat::plot
    nlohmann_json::nlohmann_json
    OpenSSL::Crypto)
