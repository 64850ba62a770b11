#include "app/command_line.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

namespace cadinspect {

bool ParseCommandLine(CLI::App& app, const std::vector<std::string>& args, int* exit_code) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    *exit_code = 0;
    return false;
  } catch (const CLI::ParseError& e) {
    std::cerr << "cadinspect " << app.get_name() << ": " << e.what() << "\n"
              << "run 'cadinspect " << app.get_name() << " --help' for the flags that exist\n";
    *exit_code = 2;
    return false;
  }
  return true;
}

void PrintError(const std::string& command, const std::string& message) {
  std::cerr << "cadinspect " << command << ": " << message << "\n";
}

int FailCommand(const std::string& command, const Status& status) {
  PrintError(command, status.message());
  return ExitCodeFor(status);
}

}  // namespace cadinspect
