// The shadelab command line: every subcommand (`shadelab --help` lists them), one file per group
// in src/cli/, each registered the same way (cli/subcommand.h).
#pragma once

namespace shadelab::cli {

// Parses argv and runs the subcommand; returns the process exit code. Errors are one line on
// stderr ("error: file:line: ...") and a non-zero code, never a crash.
int run(int argc, char** argv);

}  // namespace shadelab::cli
