// `shadelab view`: registers the classroom app's subcommand (the app itself is src/classroom/).
#pragma once
#include <functional>

namespace CLI { class App; }

namespace shadelab::cli {

struct Subcommand {
  CLI::App* app;
  std::function<int()> run;  // throws Error, as the other subcommands
};
Subcommand addViewCommand(CLI::App& parent);

}  // namespace shadelab::cli
