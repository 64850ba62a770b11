#pragma once
// Shared flag parsing for subcommands (CLI11 kept out of this header).

#include <functional>
#include <string>
#include <vector>

#include "common/status.h"

namespace CLI {
class App;
}

namespace cadinspect {

// Parses args with app; on --help prints help to stdout and returns 0 through *exit_code;
// on a parse error prints the error and what exists to stderr and sets *exit_code = 2.
// Returns true when the command should run.
bool ParseCommandLine(CLI::App& app, const std::vector<std::string>& args, int* exit_code);

// Prints "cadinspect <command>: <message>" to stderr.
void PrintError(const std::string& command, const std::string& message);
// Prints status's message for command and returns its exit code (common/status.h).
int FailCommand(const std::string& command, const Status& status);

}  // namespace cadinspect
