#pragma once
// The scene stage's flags, shared by `register` and `inspect` (CLI11 kept out of this header):
// a scan-setup YAML (--setup, its `scene:` section) first, then the flags over it.

#include <string>

#include "common/status.h"

namespace CLI {
class App;
}

namespace cadinspect {

struct SceneOptions;

struct SceneFlags {
  std::string setup_path;     // --setup
  std::string mode;           // --scene
  double sigma_mm = 0.0;      // --sigma
  std::string crop_box;       // --crop-box x0,y0,z0,x1,y1,z1
  std::string crop_sphere;    // --crop-sphere cx,cy,cz,r
  std::string crop_cylinder;  // --crop-cylinder cx,cy,cz,ax,ay,az,r,length
  std::string crop_frame;     // --crop-frame scan|cad
  std::string support_plane;  // --support-plane on|off
  std::string outliers;       // --outliers none|statistical|radius|both
  std::string clusters;       // --clusters on|off
};

// Declares the flags on app, bound to *flags.
void AddSceneFlags(CLI::App& app, SceneFlags* flags);

// The options the flags describe: the setup file's `scene:` section, then each flag given.
// kInvalidArgument for a bad flag value, the setup file's own status when it does not parse.
Status ApplySceneFlags(const SceneFlags& flags, SceneOptions* options);

}  // namespace cadinspect
