#include "gl/shader.h"

#include <glad/gl.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/error.h"

namespace shadelab::gl {
namespace fs = std::filesystem;

ShaderLoader::ShaderLoader(std::string root) : root_(std::move(root)) {}

std::string ShaderLoader::readFile(const std::string& path) const {
  if (auto it = overrides_.find(path); it != overrides_.end()) return it->second;
  if (auto it = generated_.find(path); it != generated_.end()) return it->second;
  std::ifstream in(fs::path(root_) / path, std::ios::binary);
  if (!in) throw Error((fs::path(root_) / path).string() + ": cannot open shader file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool ShaderLoader::exists(const std::string& path) const {
  return overrides_.count(path) || generated_.count(path) || fs::exists(fs::path(root_) / path);
}

static std::string versionHeader(Api api) {
  if (api == Api::Gles30)
    return "#version 300 es\nprecision highp float;\nprecision highp int;\nprecision highp sampler2D;\n"
           "precision highp samplerCube;\n"
           "#define SHADELAB_GLES 1\n";
  return "#version 330 core\n";
}

// "#line N S" with the file index in the line number as well (S * kLinesPerFile + N): Mesa
// reports source string 0 for some errors inside included files (undeclared identifiers), so
// mapDriverLog() reads the file from the line number, which every driver reports faithfully.
static constexpr int kLinesPerFile = 100000;
static std::string lineDirective(int index, int line) {
  return "#line " + std::to_string(index * kLinesPerFile + line) + " " + std::to_string(index) + "\n";
}

ShaderSource ShaderLoader::load(const std::string& path, Api api) const {
  ShaderSource out;
  out.text = versionHeader(api);
  std::vector<std::string> stack, done;
  expand(path, stack, done, out);
  return out;
}

void ShaderLoader::expand(const std::string& path, std::vector<std::string>& stack,
                          std::vector<std::string>& done, ShaderSource& out) const {
  const std::string text = readFile(path);
  stack.push_back(path);
  done.push_back(path);
  const int index = int(out.files.size());
  out.files.push_back((fs::path(root_).filename() / path).string());
  out.text += lineDirective(index, 1);
  static const std::regex includeRe(R"(^\s*#\s*include\s*\"([^\"]+)\"\s*$)");
  static const std::regex versionRe(R"(^\s*#\s*version\b)");
  std::istringstream lines(text);
  std::string line;
  for (int lineNo = 1; std::getline(lines, line); ++lineNo) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::smatch m;
    const std::string where = out.files[index] + ":" + std::to_string(lineNo);
    if (std::regex_search(line, versionRe))
      throw Error(where + ": remove #version; the loader adds it for the context's API");
    if (!std::regex_match(line, m, includeRe)) {
      out.text += line + "\n";
      continue;
    }
    std::string inc = m[1];
    if (inc.size() > 1 && inc[0] == '@') {
      auto it = aliases_.find(inc);
      if (it == aliases_.end()) throw Error(where + ": unknown include alias \"" + inc + "\"");
      inc = it->second;
    }
    // Relative to the including file first, then to the glsl/ root.
    const std::string local = (fs::path(path).parent_path() / inc).lexically_normal().string();
    const bool localExists = exists(local);
    const std::string target = localExists ? local : fs::path(inc).lexically_normal().string();
    if (std::find(stack.begin(), stack.end(), target) != stack.end()) {
      std::string cycle;
      for (const std::string& s : stack) cycle += s + " -> ";
      throw Error(where + ": include cycle: " + cycle + target);
    }
    if (!exists(target))
      throw Error(where + ": cannot find include \"" + inc + "\"");
    if (std::find(done.begin(), done.end(), target) == done.end()) expand(target, stack, done, out);
    out.text += lineDirective(index, lineNo + 1);
  }
  stack.pop_back();
}

std::string mapDriverLog(const std::string& log, const std::vector<std::string>& files) {
  static const std::regex mesaRe(R"(^(\d+):(\d+)\((\d+)\))");  // Mesa:   0:12(5): error: ...
  static const std::regex nvRe(R"(^(\d+)\((\d+)\))");          // NVIDIA: 0(12) : error C...
  std::istringstream lines(log);
  std::string line, out;
  while (std::getline(lines, line)) {
    std::smatch m;
    // The file comes from the encoded line number (see lineDirective), not the source number.
    auto place = [&](const std::string& lineText) {
      const long l = std::stol(lineText);
      const size_t i = size_t(l / kLinesPerFile);
      return (i < files.size() ? files[i] : "source " + std::to_string(i)) + ":" + std::to_string(l % kLinesPerFile);
    };
    if (std::regex_search(line, m, mesaRe))
      line = place(m[2]) + ":" + m[3].str() + m.suffix().str();
    else if (std::regex_search(line, m, nvRe))
      line = place(m[2]) + m.suffix().str();
    if (!line.empty()) out += line + "\n";
  }
  return out;
}

static GLuint compile(GLenum stage, const ShaderSource& src) {
  GLuint s = glCreateShader(stage);
  const char* text = src.text.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0, len = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
    std::string log(size_t(std::max(len, 1)), '\0');
    glGetShaderInfoLog(s, len, nullptr, log.data());
    glDeleteShader(s);
    std::string mapped = mapDriverLog(log.c_str(), src.files);
    const std::string first = mapped.substr(0, mapped.find('\n'));
    throw Error(first + "\n" + std::string(stage == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                " shader failed to compile; driver log:\n" + mapped);
  }
  return s;
}

Program::Program(const ShaderSource& vertex, const ShaderSource& fragment) {
  GLuint vs = compile(GL_VERTEX_SHADER, vertex);
  GLuint fsh = 0;
  try {
    fsh = compile(GL_FRAGMENT_SHADER, fragment);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  id_ = glCreateProgram();
  glAttachShader(id_, vs);
  glAttachShader(id_, fsh);
  glLinkProgram(id_);
  glDeleteShader(vs);
  glDeleteShader(fsh);
  GLint ok = 0;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetProgramiv(id_, GL_INFO_LOG_LENGTH, &len);
    std::string log(size_t(std::max(len, 1)), '\0');
    glGetProgramInfoLog(id_, len, nullptr, log.data());
    glDeleteProgram(id_);
    id_ = 0;
    throw Error((fragment.files.empty() ? std::string("program") : fragment.files[0]) +
                ": program failed to link; driver log:\n" + mapDriverLog(log.c_str(), fragment.files));
  }
}

Program::~Program() {
  if (id_) glDeleteProgram(id_);
}

int Program::uniform(const std::string& name) const { return glGetUniformLocation(id_, name.c_str()); }

}  // namespace shadelab::gl
