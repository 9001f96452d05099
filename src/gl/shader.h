// GLSL sources and programs. Files under glsl/ carry no #version: the loader prepends it for
// the context's API, resolves #include "..." (once per file, cycles refused) and emits #line so
// that driver messages are mapped back to the original file and line.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "gl/context.h"

namespace shadelab::gl {

struct ShaderSource {
  std::string text;                // ready for glShaderSource
  std::vector<std::string> files;  // source-string number (in #line) -> file path for messages
};

class ShaderLoader {
 public:
  explicit ShaderLoader(std::string root);  // root: the glsl/ folder
  const std::string& root() const { return root_; }
  // "#include \"@name\"" resolves to path (e.g. @technique -> reflection/equirect_mirror.glsl).
  void setAlias(const std::string& name, const std::string& path) { aliases_[name] = path; }
  // Replaces a file's text without touching the disk (tests use it to break a shader).
  void setOverride(const std::string& path, std::string text) { overrides_[path] = std::move(text); }
  void clearOverrides() { overrides_.clear(); }
  // A file made by the program rather than read from glsl/ (a list generated from a C++ table);
  // an override still replaces it, clearOverrides() leaves it.
  void setGenerated(const std::string& path, std::string text) { generated_[path] = std::move(text); }
  // Throws Error "file:line: ..." for a missing file, missing include or include cycle.
  ShaderSource load(const std::string& path, Api api) const;
  std::string readFile(const std::string& path) const;  // root-relative, overrides applied
 private:
  void expand(const std::string& path, std::vector<std::string>& stack, std::vector<std::string>& done,
              ShaderSource& out) const;
  std::string root_;
  bool exists(const std::string& path) const;  // an override, a generated file or a file on disk
  std::map<std::string, std::string> aliases_, overrides_, generated_;
};

// Rewrites a driver log's "N:LINE(COL)" (Mesa) or "N(LINE)" (NVIDIA) to "file:LINE:COL".
std::string mapDriverLog(const std::string& log, const std::vector<std::string>& files);

// A linked program; a compile or link failure throws Error with file:line and the driver's log,
// so nothing renders with a broken program.
class Program {
 public:
  Program(const ShaderSource& vertex, const ShaderSource& fragment);
  ~Program();
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;
  unsigned id() const { return id_; }
  int uniform(const std::string& name) const;  // -1 when absent or optimised out
 private:
  unsigned id_ = 0;
};

}  // namespace shadelab::gl
