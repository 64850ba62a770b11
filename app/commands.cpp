#include "app/commands.h"

#include <cstdio>
#include <iostream>

#include "common/version.h"

namespace cadinspect {

const std::vector<Command>& Commands() {
  static const std::vector<Command> kCommands = {
      {"help", "list the subcommands", RunHelpCommand},
      {"version", "print the version", RunVersionCommand},
      {"info", "describe a CAD model, mesh or scan file", RunInfoCommand},
      {"deviation", "signed distance of an aligned scan to the exact CAD faces (CSV)", RunDeviationCommand},
      {"simulate", "simulate a laser scan of a CAD model, with ground truth", RunSimulateCommand},
      {"register", "register a scan to its CAD model (robust LMedS-ICP), write pose.json", RunRegisterCommand},
      {"inspect", "inspect a scan against its CAD and tolerances: PASS/REWORK/FAIL/INCONCLUSIVE", RunInspectCommand},
      {"segment", "label every scan point with its CAD face, write labels.csv", RunSegmentCommand},
      {"report", "re-render the PDF conformance report of a result directory", RunReportCommand},
      {"batch", "inspect many parts (a manifest, or scans appearing in a folder) into the history database", RunBatchCommand},
      {"spc", "statistical process control of a characteristic over the inspected parts: charts, rules, Cp/Cpk", RunSpcCommand},
      {"view", "interactive viewer of a result (or of raw inputs, inspected on the fly)", RunViewCommand},
  };
  return kCommands;
}

int RunHelpCommand(const std::vector<std::string>&) {
  std::cout << "cadinspect " << CADINSPECT_VERSION
            << ": checks a manufactured part's scan against its CAD model\n\n"
               "usage: cadinspect <command> [flags]   (cadinspect <command> --help for its flags)\n\n"
               "commands:\n";
  for (const Command& c : Commands()) std::printf("  %-12s %s\n", c.name, c.summary);
  std::cout << "\nexit codes: 0 ok/PASS, 10 REWORK, 20 FAIL, 30 INCONCLUSIVE, 2 usage error,\n"
               "            3 unreadable or invalid input, 4 internal error\n";
  return 0;
}

int RunVersionCommand(const std::vector<std::string>&) {
  std::cout << "cadinspect " << CADINSPECT_VERSION << "\n";
  return 0;
}

int RunCadinspect(int argc, char** argv) {
  if (argc < 2) return RunHelpCommand({});
  const std::string name = argv[1];
  if (name == "--help" || name == "-h") return RunHelpCommand({});
  if (name == "--version") return RunVersionCommand({});
  const std::vector<std::string> args(argv + 2, argv + argc);
  for (const Command& c : Commands()) {
    if (name == c.name) {
      try {
        return c.run(args);
      } catch (const std::exception& e) {
        std::cerr << "cadinspect " << name << ": internal error: " << e.what() << "\n";
        return 4;
      }
    }
  }
  std::cerr << "cadinspect: unknown command '" << name << "'; commands are:";
  for (const Command& c : Commands()) std::cerr << " " << c.name;
  std::cerr << "\n";
  return 2;
}

}  // namespace cadinspect
