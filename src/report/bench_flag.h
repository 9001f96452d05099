// A benchmark's flag, declared in report/benchmarks.h beside the option it sets and bound to the
// command line by cli/bench_command.cpp (this layer knows no CLI library): its names as CLI11 spells
// them ("--env,-e"; "!--no-memory" for a switch that clears its bool), the option, its help, and
// what a valid value is, checked before the benchmark runs.
#pragma once
#include <string>
#include <variant>
#include <vector>

namespace shadelab::report {

struct BenchFlag {
  using Target = std::variant<int*, double*, bool*, std::string*, std::vector<std::string>*, std::vector<int>*,
                              std::vector<double>*>;
  enum class Check { None, Range, ChainLevels, AboveZero };
  std::string names;
  Target target;
  std::string help = "";
  Check check = Check::None;
  double lo = 0, hi = 0;       // Range: [lo, hi], whole numbers for an int; ChainLevels: hi, the most
  std::string example = "";    // AboveZero: a valid value, shown with a refusal
  bool showDefault = true;     // its default in --help
  bool commaList = true;       // a list: "a,b,c" as well as repeated (false: a value may hold commas)

  BenchFlag within(double l, double h) const { return with([&](BenchFlag& f) { f.check = Check::Range, f.lo = l, f.hi = h; }); }
  BenchFlag chainLevels(int most) const { return with([&](BenchFlag& f) { f.check = Check::ChainLevels, f.hi = most; }); }
  BenchFlag aboveZero(std::string e) const { return with([&](BenchFlag& f) { f.check = Check::AboveZero, f.example = e; }); }
  BenchFlag noDefault() const { return with([](BenchFlag& f) { f.showDefault = false; }); }
  BenchFlag repeated() const { return with([](BenchFlag& f) { f.commaList = false; }); }

 private:
  template <class F>
  BenchFlag with(F f) const {
    BenchFlag c = *this;
    f(c);
    return c;
  }
};
using BenchFlags = std::vector<BenchFlag>;

}  // namespace shadelab::report
