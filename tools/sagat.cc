// The `sagat` command: one binary, one subcommand per job.
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "sagat/common/error.h"
#include "sagat/common/version.h"
#include "sagat/tools/command.h"

namespace sagat::tools {
namespace {
int g_exit_code = kExitOk;
}  // namespace
void SetExitCode(int code) { g_exit_code = code; }
int GetExitCode() { return g_exit_code; }
}  // namespace sagat::tools

int main(int argc, char** argv) {
  CLI::App app{"sagat: self-assessment of grasp affordance transfer, physically rolled out"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("sagat ") + sagat::kVersion);
  // subcommands, one line each
  sagat::tools::AddRenderCommand(&app);
  sagat::tools::AddDmpCommand(&app);
  sagat::tools::AddRolloutCommand(&app);
  sagat::tools::AddDemoCommand(&app);
  sagat::tools::AddLearnCommand(&app);
  sagat::tools::AddScoreCommand(&app);
  sagat::tools::AddTransferCommand(&app);
  sagat::tools::AddBatchCommand(&app);
  sagat::tools::AddBenchCommand(&app);
  sagat::tools::AddExperimentCommand(&app);
  sagat::tools::AddObjectsCommand(&app);
  sagat::tools::AddCandidatesCommand(&app);
  sagat::tools::AddShowCommand(&app);
  sagat::tools::AddTaskCommand(&app);
  sagat::tools::AddSpillCommand(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : sagat::tools::kExitBadInput;
  } catch (const sagat::InputError& e) {
    std::fprintf(stderr, "sagat: error: %s\n", e.what());
    return sagat::tools::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sagat: internal error: %s\n", e.what());
    return sagat::tools::kExitFailure;
  }
  return sagat::tools::GetExitCode();
}
