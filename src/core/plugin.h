// Plug-in shared objects shipped beside the shadelab binaries (the OpenImageIO image path, the
// classroom app), opened with dlopen only by the commands that need them, so that every other
// command starts without their libraries.
#pragma once
#include <string>

namespace shadelab {

// Opens (once) the plug-in `file` (e.g. "shadelab-oiio.so") from $SHADELAB_PLUGIN_DIR, else the
// folder of the running binary, else the build folder. Throws Error saying where it looked and
// what the dynamic loader said.
void* openPlugin(const std::string& file);

// A symbol of an opened plug-in; throws Error naming both when it is missing.
void* pluginSymbol(void* handle, const std::string& file, const char* symbol);

}  // namespace shadelab
