// Small helpers shared by the tests.
#pragma once
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/paths.h"

namespace shadelab::test {

inline std::string tmpDir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(SHADELAB_TEST_TMP) / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

inline std::string writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

inline std::string mediaPath(const std::string& rel) { return shadelab::dataDir() + "/media/" + rel; }

// The message of the Error that f throws ("" when it throws none).
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace shadelab::test
