#include "core/timing.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <memory>
#include <string>

namespace shadelab {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double wallMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double processCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

void evictCaches() {
  constexpr size_t kBytes = size_t(256) << 20;  // above any last-level cache here
  static const std::unique_ptr<char[]> junk(new char[kBytes]());
  for (size_t i = 0; i < kBytes; i += 64) junk[i] = char(junk[i] + 1);
}

double medianMs(int runs, const std::function<void()>& f, TimingMode mode) {
  std::vector<double> ms;
  for (int i = 0; i < std::max(runs, 1); ++i) {
    if (mode.cold) evictCaches();
    const double t0 = mode.cpuTime ? processCpuMs() : wallMs();
    f();
    ms.push_back((mode.cpuTime ? processCpuMs() : wallMs()) - t0);
  }
  return median(ms);
}

WallAndCpu medianWallAndCpuMs(int runs, const std::function<void()>& f) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < std::max(runs, 1); ++i) {
    const double w0 = wallMs(), c0 = processCpuMs();
    f();
    cpu.push_back(processCpuMs() - c0);
    wall.push_back(wallMs() - w0);
  }
  return {median(wall), median(cpu)};
}

namespace {
// A "Vm...:  N kB" line of /proc/self/status, in bytes; -1 when absent.
double procStatusBytes(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(in, line))
    if (line.compare(0, k.size(), k) == 0) return 1024.0 * std::stod(line.substr(k.size()));
  return -1.0;
}
}  // namespace

double peakExtraBytes(const std::function<void()>& f) {
#ifdef __GLIBC__
  malloc_trim(0);  // freed memory the heap still holds would hide what f allocates
#endif
  const double before = procStatusBytes("VmRSS");
  std::ofstream reset("/proc/self/clear_refs");
  const bool canReset = before >= 0 && reset && (reset << "5").flush();
  reset.close();
  f();
  if (!canReset) return -1.0;
  const double peak = procStatusBytes("VmHWM");
  return peak < 0 ? -1.0 : std::max(0.0, peak - before);
}

}  // namespace shadelab
