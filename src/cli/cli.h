// The shadelab command line: every subcommand (`shadelab --help` lists them) is a CLI11
// subcommand and what runs it (cli/subcommand.h), each added by the adder in its own file,
// cli/<subcommand>_command.cpp (addRenderCommand, addShCommand, ...; bench's adder adds advise's
// after it); cli.cpp is the dispatcher.
#pragma once

namespace shadelab::cli {

// Parses argv and runs the subcommand; returns the process exit code. Errors are one line on
// stderr ("error: file:line: ...") and a non-zero code, never a crash.
int run(int argc, char** argv);

}  // namespace shadelab::cli
