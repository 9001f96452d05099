#include "core/lesson_list.h"

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "core/paths.h"

namespace shadelab {
namespace fs = std::filesystem;

std::vector<std::string> lessonFiles() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(fs::path(shadelab::dataDir()) / "config" / "lessons", ec))
    if (f.path().extension() == ".toml") out.push_back(f.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string lessonPath(const std::string& name) {
  if (fs::exists(name) && fs::is_regular_file(name)) return name;
  std::string known;
  for (const std::string& f : lessonFiles()) {
    const std::string stem = fs::path(f).stem().string();
    if (stem == name || stem.substr(0, stem.find('-')) == name || stem.substr(stem.find('-') + 1) == name) return f;
    known += (known.empty() ? "" : ", ") + stem;
  }
  throw Error("--lesson " + name + ": no such lesson (known: " + known + ")");
}

}  // namespace shadelab
