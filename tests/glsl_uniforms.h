// What a GLSL program declares, read from its text (includes resolved by the loader): its
// uniforms (type, array length) and its `const` scalars, so tests can hold them to the C++ side.
#pragma once
#include <map>
#include <regex>
#include <string>

#include "core/params.h"

namespace shadelab::test {

struct GlslUniform {
  std::string type;
  int arrayLength = 0;  // 0: not an array; -1: sized by a constant the text names
};

inline std::string stripGlslComments(const std::string& text) {
  return std::regex_replace(std::regex_replace(text, std::regex(R"(/\*[\s\S]*?\*/)"), " "), std::regex(R"(//[^\n]*)"), "");
}

inline std::map<std::string, GlslUniform> glslUniforms(const std::string& text) {
  std::map<std::string, GlslUniform> out;
  const std::string code = stripGlslComments(text);
  static const std::regex re(R"(\buniform\s+(?:(?:lowp|mediump|highp)\s+)?(\w+)\s+(\w+)\s*(?:\[\s*(\w+)\s*\])?\s*;)");
  for (auto it = std::sregex_iterator(code.begin(), code.end(), re); it != std::sregex_iterator(); ++it) {
    GlslUniform u{(*it)[1], 0};
    if ((*it)[3].matched) {
      const std::string n = (*it)[3];
      u.arrayLength = std::isdigit(static_cast<unsigned char>(n[0])) ? std::stoi(n) : -1;
    }
    out[(*it)[2]] = u;
  }
  return out;
}

// The value of `const <int|float> name = <literal>;` in text; NaN when it is not there.
inline double glslConstant(const std::string& text, const std::string& name) {
  const std::regex re("\\bconst\\s+(?:int|float)\\s+" + name + "\\s*=\\s*([-+0-9.eE]+)\\s*;");
  std::smatch m;
  const std::string code = stripGlslComments(text);
  return std::regex_search(code, m, re) ? std::stod(m[1]) : std::nan("");
}

// The GLSL type a parameter's uniform has (core/params.h: a choice is passed as its index).
inline const char* glslTypeOf(ParamType t) {
  switch (t) {
    case ParamType::Float: return "float";
    case ParamType::Int:
    case ParamType::Choice: return "int";
    case ParamType::Bool: return "bool";
    case ParamType::Color:
    case ParamType::Direction: return "vec3";
  }
  return "?";
}

}  // namespace shadelab::test
