// `cadinspect view`: runs the viewer executable cadinspect-view (app/viewer_main.cpp), which
// sits next to cadinspect, with the same arguments. Keeping Qt and VTK out of cadinspect keeps
// every other command's start at a few hundredths of a second.

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "app/command_line.h"
#include "app/commands.h"

namespace cadinspect {

int RunViewCommand(const std::vector<std::string>& args) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path viewer = self.parent_path() / "cadinspect-view";
  if (ec || access(viewer.c_str(), X_OK) != 0) {
    PrintError("view", viewer.string() + " not found: this cadinspect was built without the viewer "
                       "(install qtbase5-dev, libvtk9-dev and libvtk9-qt-dev, then rebuild)");
    return 2;
  }
  std::vector<std::string> words{viewer.string()};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  execv(viewer.c_str(), argv.data());
  PrintError("view", viewer.string() + ": cannot be started: " + std::error_code(errno, std::generic_category()).message());
  return 4;
}

}  // namespace cadinspect
