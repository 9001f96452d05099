#include "core/paths.h"

namespace shadelab {
const std::string& dataDir() {
  static const std::string dir = SHADELAB_SOURCE_DIR;
  return dir;
}
const std::string& pluginBuildDir() {
#ifdef SHADELAB_PLUGIN_BUILD_DIR
  static const std::string dir = SHADELAB_PLUGIN_BUILD_DIR;
#else
  static const std::string dir;
#endif
  return dir;
}
}  // namespace shadelab
