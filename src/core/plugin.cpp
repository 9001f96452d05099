#include "core/plugin.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <vector>

#include "core/error.h"
#include "core/paths.h"

namespace shadelab {
namespace fs = std::filesystem;

void* openPlugin(const std::string& file) {
  static std::mutex m;
  static std::map<std::string, void*> opened;
  std::lock_guard<std::mutex> lock(m);
  if (auto it = opened.find(file); it != opened.end()) return it->second;
  std::vector<fs::path> dirs;
  if (const char* d = std::getenv("SHADELAB_PLUGIN_DIR"); d && *d) dirs.emplace_back(d);
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(self.parent_path());
  if (!pluginBuildDir().empty()) dirs.emplace_back(pluginBuildDir());
  std::string tried;
  for (const fs::path& d : dirs) {
    const fs::path p = d / file;
    if (!fs::exists(p, ec)) {
      tried += (tried.empty() ? "" : ", ") + p.string();
      continue;
    }
    // RTLD_LOCAL: the plug-in's symbols (it carries its own copies of the lab's) stay its own.
    if (void* h = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL)) return opened[file] = h;
    const char* why = dlerror();
    throw Error("cannot load the plug-in " + p.string() + " (" + (why ? why : "dlopen failed") + ")");
  }
  throw Error("the plug-in " + file + " is not installed (looked for " + tried +
              "; set SHADELAB_PLUGIN_DIR to its folder)");
}

void* pluginSymbol(void* handle, const std::string& file, const char* symbol) {
  void* s = dlsym(handle, symbol);
  if (!s) throw Error("the plug-in " + file + " lacks " + symbol + " (built from another version of shadelab?)");
  return s;
}

}  // namespace shadelab
