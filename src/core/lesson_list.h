// Lessons (config/lessons/*.toml): one config per lecture slide, with a [lesson] title and
// caption; the app steps through them in file-name order. No GL: `view --lesson` resolves the
// name before the app's plug-in is opened.
#pragma once
#include <string>
#include <vector>

namespace shadelab {

std::vector<std::string> lessonFiles();  // config/lessons/*.toml of the source tree, sorted
// A lesson by name ("16-sh-basis", its number "16", or a path); throws Error naming the known ones.
std::string lessonPath(const std::string& name);

}  // namespace shadelab
