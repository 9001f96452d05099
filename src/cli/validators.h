// Flag checks shared by the subcommands, with messages a user reads in one line (CLI11's own
// PositiveNumber prints its range's upper end, DBL_MAX, in all of its 309 digits).
#pragma once
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

namespace shadelab::cli {

// A finite number above 0; `example` is shown with the refusal ("e.g. 0.01").
inline CLI::Validator aboveZero(const std::string& example) {
  return CLI::Validator(
      [example](std::string& v) {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != '\0' || !std::isfinite(x) || !(x > 0.0))
          return "must be a finite number above 0, e.g. " + example + " (was '" + v.substr(0, 60) + "')";
        return std::string();
      },
      "NUMBER > 0");
}

}  // namespace shadelab::cli
