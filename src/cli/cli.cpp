#include "cli/cli.h"

#include <CLI/CLI.hpp>

#include <omp.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <regex>
#include <string>
#include <system_error>

#include "cli/advise_command.h"
#include "cli/bench_command.h"
#include "cli/compare_command.h"
#include "cli/convert_command.h"
#include "cli/eval_command.h"
#include "cli/export_command.h"
#include "cli/list_command.h"
#include "cli/ltc_command.h"
#include "cli/maps_command.h"
#include "cli/prefilter_command.h"
#include "cli/render_command.h"
#include "cli/scene_command.h"
#include "cli/sh_command.h"
#include "cli/view_command.h"
#include "core/error.h"
#include "core/exit_codes.h"
#include "core/fatal_signals.h"
#include "core/limits.h"
#include "core/process.h"

namespace shadelab::cli {
namespace {

// An error about a file being written names the file the user asked for: the staging folder
// (core/output_set.h) and a writer's temporary (".NAME.partial.PID.N.EXT") are taken out.
std::string userPaths(std::string m) {
  static const std::regex staging(R"(\.shadelab-staging-[0-9]+-[0-9a-f]+/)");
  static const std::regex partial(R"((^|[/ "'(])\.([^/ "']+)\.partial\.[0-9]+(\.[0-9]+)?)");
  m = std::regex_replace(m, staging, "");
  return std::regex_replace(m, partial, "$1$2");
}

}  // namespace

// A flag given an empty value is an error in every subcommand (`--cache ''`, `--lesson ''`):
// never the default, never 0.
void refuseEmptyValues(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    if (o->count() == 0 || o->get_type_size_max() == 0) continue;  // not given, or a flag without a value
    for (const std::string& r : o->results())
      if (r.find_first_not_of(" \t") == std::string::npos) throw Error(o->get_name() + " was given an empty value");
  }
  for (const CLI::App* sub : app.get_subcommands()) refuseEmptyValues(*sub);
}

// What was printed reaches stdout, or the run fails: `> /dev/full` is an error (one line, exit
// != 0); a closed pipe ends quietly, as Unix tools do (SIGPIPE, or EPIPE where it is ignored).
// A run that already printed its error line keeps it as the one line.
int finishOutput(int rc, int errorCode, bool errorPrinted = false) {
  std::cout.flush();
  errno = 0;
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout;
  if (!failed || errorPrinted) return rc;
  const int e = errno;
  if (e == EPIPE) return rc ? rc : errorCode;
  std::fprintf(stderr, "error: stdout: cannot write what was printed (%s)\n", e ? std::strerror(e) : "a write failed");
  return rc ? rc : errorCode;
}

int run(int argc, char** argv) {
  fatal::ignoreFileSizeSignal();  // a file over `ulimit -f` is a failed write (one line), not a core dump
  CLI::App app{"shadelab: a shading lab for area, ambient and environment lighting"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "help for every subcommand");

  Subcommands subs;  // every subcommand, in the order --help lists them
  addRenderCommand(app, subs);
  addCompareCommand(app, subs);
  addEvalCommand(app, subs);
  addListCommand(app, subs);
  addShCommand(app, subs);
  addSceneCommand(app, subs);
  addExportCommand(app, subs);
  addConvertCommand(app, subs);
  addMapsCommand(app, subs);
  addBenchCommand(app, subs);
  addAdviseCommand(app, subs);
  addPrefilterCommand(app, subs);
  addLtcCommand(app, subs);
  addViewCommand(app, subs);
  // A parse error's exit code: that of the subcommand argv[1] names.
  int parseErrorCode = exitcode::kError.code;
  for (const Subcommand& s : subs)
    if (argc > 1 && s.app->get_parent() == &app && s.app->check_name(argv[1])) parseErrorCode = s.errorCode;
  try {
    // CLI11 says "A subcommand is required" for `shadelab rendr`: the word is named here.
    if (argc > 1 && argv[1][0] != '-') {
      std::string known;
      bool found = false;
      for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) {
        known += (known.empty() ? "" : ", ") + s->get_name();
        found = found || s->check_name(argv[1]);
      }
      if (!found) {
        std::fprintf(stderr, "error: unknown subcommand '%s' (known: %s; see --help)\n", limits::echo(argv[1]).c_str(), known.c_str());
        return exitcode::kError.code;
      }
    }
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return finishOutput(app.exit(e), exitcode::kError.code);
  } catch (const CLI::CallForAllHelp& e) {
    return finishOutput(app.exit(e), exitcode::kError.code);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == int(CLI::ExitCodes::Success)) return finishOutput(app.exit(e), exitcode::kError.code);  // --version and the like
    // One line, like every other error (CLI11's own print adds a second), and the exit code of
    // every other error: CLI11's own codes (104 for a bad number, 105 for one out of range, 109
    // for an unknown flag, ...) are not shadelab's (core/exit_codes.h).
    std::fprintf(stderr, "error: %s (see --help)\n", limits::oneLine(e.what()).c_str());
    return parseErrorCode;
  }
  const Subcommand* chosen = nullptr;
  for (const Subcommand& s : subs)
    if (*s.app) {
      chosen = &s;
      break;
    }
  const int errorCode = chosen ? chosen->errorCode : exitcode::kError.code;
  int rc = 0;
  bool errorPrinted = false;  // a failure's one error line is out
  try {
    refuseEmptyValues(app);
    if (chosen) {
      // The CPU work's threads, checked before any work: libgomp would print its own line.
      if (chosen->startsThreads) checkThreadsCanStart(omp_get_max_threads());
      rc = chosen->run();
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", limits::oneLine(userPaths(e.what())).c_str());
    rc = errorCode;
    errorPrinted = true;
  } catch (const InternalError& e) {
    std::fprintf(stderr, "error: %s (a bug in shadelab: please report it)\n", limits::oneLine(e.what()).c_str());
    rc = exitcode::kInternal.code;
    errorPrinted = true;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory (inputs are bounded by the limits in docs/limits.md; please report this)\n");
    rc = errorCode;
    errorPrinted = true;
  } catch (const std::system_error& e) {
    std::fprintf(stderr, "error: %s (%s)\n", limits::oneLine(e.what()).c_str(),
                 e.code() == std::errc::resource_unavailable_try_again ? "a thread or process could not be started" : "a system call failed");
    rc = errorCode;
    errorPrinted = true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", limits::oneLine(e.what()).c_str());
    rc = errorCode;
    errorPrinted = true;
  }
  return finishOutput(rc, errorCode, errorPrinted);
}

}  // namespace shadelab::cli
