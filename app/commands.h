#pragma once
// The cadinspect subcommand table. Each subcommand binds its flags to its stage's Options and
// returns a process exit code (DESIGN.md: 0 ok/PASS, 10 REWORK, 20 FAIL, 30 INCONCLUSIVE,
// 2 usage, 3 unreadable/invalid input, 4 internal error).

#include <string>
#include <vector>

namespace cadinspect {

// args excludes the program and subcommand names.
using CommandFunction = int (*)(const std::vector<std::string>& args);

struct Command {
  const char* name;
  const char* summary;
  CommandFunction run;
};

const std::vector<Command>& Commands();
// Dispatches argv (program name first); prints help on no arguments.
int RunCadinspect(int argc, char** argv);

int RunHelpCommand(const std::vector<std::string>& args);
int RunVersionCommand(const std::vector<std::string>& args);
int RunInfoCommand(const std::vector<std::string>& args);
int RunDeviationCommand(const std::vector<std::string>& args);
int RunSimulateCommand(const std::vector<std::string>& args);
int RunInspectCommand(const std::vector<std::string>& args);
int RunRegisterCommand(const std::vector<std::string>& args);
int RunSegmentCommand(const std::vector<std::string>& args);
int RunReportCommand(const std::vector<std::string>& args);
int RunViewCommand(const std::vector<std::string>& args);
int RunBatchCommand(const std::vector<std::string>& args);
int RunSpcCommand(const std::vector<std::string>& args);

}  // namespace cadinspect
