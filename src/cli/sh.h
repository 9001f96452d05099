// `shadelab sh`: an environment's spherical-harmonic coefficients, spectrum, or a GLSL snippet.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace shadelab::cli {

struct ShCommand {
  std::string env, window = "none";
  int order = 3;
  float rotation = 0;
  bool json = false, glsl = false;
  CLI::App* add(CLI::App& app);  // registers the subcommand
  int run() const;               // throws Error on bad input
};

}  // namespace shadelab::cli
