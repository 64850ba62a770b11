#include <CLI/CLI.hpp>

#include "app/command_line.h"
#include "app/commands.h"

namespace cadinspect {

int RunInfoCommand(const std::vector<std::string>& args) {
  CLI::App app("Describe a CAD model, mesh or scan file", "info");
  std::string path;
  bool json = false;
  app.add_option("file", path, "file to describe")->required();
  app.add_flag("--json", json, "print one JSON object instead of text");
  int exit_code = 0;
  if (!ParseCommandLine(app, args, &exit_code)) return exit_code;
  PrintError("info", path + ": no reader for this file yet");
  return 3;
}

}  // namespace cadinspect
