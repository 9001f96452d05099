#pragma once
// Where the lab finds its data (glsl/, media/, config/) and its plug-ins when run from the build
// folder. Only paths.cpp sees the configure-time defines, so no other object file depends on
// where the tree was checked out (compiler caches then share objects between checkouts).
#include <string>

namespace shadelab {
// The source tree, or the page's packed file system.
const std::string& dataDir();
// The build folder, a last place to look for plug-ins; empty when none was configured.
const std::string& pluginBuildDir();
}  // namespace shadelab
