// `shadelab bench` (the speed/accuracy sweep, CSV/JSON, charts and an HTML report) and
// `shadelab advise` (the cheapest technique whose measured error is within a budget).
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace shadelab::cli {

std::function<int()> addBenchCommands(CLI::App& app);

}  // namespace shadelab::cli
