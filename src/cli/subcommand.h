// How every `shadelab` subcommand is registered: its file, cli/<subcommand>_command.cpp, has an
// adder (add<Name>Command, declared in its _command.h) that adds the CLI11 subcommand with its
// flags and appends what runs it once parsed; cli.cpp calls every adder and runs the one given.
#pragma once
#include <functional>
#include <vector>

#include "core/exit_codes.h"

namespace CLI { class App; }

namespace shadelab::cli {

struct Subcommand {
  CLI::App* app;
  std::function<int()> run;  // the exit code; throws Error on bad input
  int errorCode = exitcode::kError.code;  // its exit code for an error (compare has its own)
  bool startsThreads = true;  // its OpenMP threads are checked before it runs (libgomp would print its own line)
};
using Subcommands = std::vector<Subcommand>;

}  // namespace shadelab::cli
