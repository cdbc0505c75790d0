#pragma once
// Each `sagat` subcommand lives in its own tools/<name>_command.cc and registers itself on the
// CLI11 app through one Add<Name>Command() function declared here. Commands parse arguments,
// call the library and print; the logic lives in the library modules.

#include <CLI/CLI.hpp>

namespace sagat::tools {

// Exit codes shared by every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // the work ran but reported failures
inline constexpr int kExitBadInput = 2;  // bad input: nothing was written

// The process exit code a subcommand's callback asks for (default kExitOk).
void SetExitCode(int code);
int GetExitCode();

// one Add<Name>Command() per subcommand
void AddRenderCommand(CLI::App* app);
void AddDmpCommand(CLI::App* app);
void AddRolloutCommand(CLI::App* app);
void AddDemoCommand(CLI::App* app);
void AddObjectsCommand(CLI::App* app);
void AddCandidatesCommand(CLI::App* app);
void AddShowCommand(CLI::App* app);
void AddTaskCommand(CLI::App* app);

void AddLearnCommand(CLI::App* app);
void AddScoreCommand(CLI::App* app);
void AddTransferCommand(CLI::App* app);
void AddBatchCommand(CLI::App* app);  // batch and merge
void AddBenchCommand(CLI::App* app);
void AddSpillCommand(CLI::App* app);
void AddExperimentCommand(CLI::App* app);

}  // namespace sagat::tools
