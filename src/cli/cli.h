// The shadelab command line: every subcommand (`shadelab --help` lists them) is a CLI11
// subcommand and what runs it (cli/subcommand.h). render, compare, eval and list are added in
// cli.cpp's run(); the others each by an adder in their own file of src/cli/ (addShCommand, ...).
#pragma once

namespace shadelab::cli {

// Parses argv and runs the subcommand; returns the process exit code. Errors are one line on
// stderr ("error: file:line: ...") and a non-zero code, never a crash.
int run(int argc, char** argv);

}  // namespace shadelab::cli
