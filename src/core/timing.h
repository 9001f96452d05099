// How the lab times (every benchmark, the sweep, the app's frame times): the median of several runs, wall clock or the process's CPU time
// (on a machine shared with others, what the work costs rather than how long the scheduler made
// it wait), optionally after evicting the caches (a map read from memory, not from cache).
#pragma once
#include <functional>
#include <vector>

namespace shadelab {

struct TimingMode {
  bool cold = false;     // evict the caches before each run (evictCaches)
  bool cpuTime = false;  // process CPU time (all threads) instead of wall time
};

double median(std::vector<double> v);  // 0 for none; the mean of the middle two for an even count
double medianMs(int runs, const std::function<void()>& f, TimingMode mode = {});
// Both clocks over the same runs: the median wall time and the median process CPU time.
struct WallAndCpu {
  double wallMs, cpuMs;
};
WallAndCpu medianWallAndCpuMs(int runs, const std::function<void()>& f);
double wallMs();        // a steady clock, in ms
double processCpuMs();  // user + system time of this process, in ms
// Writes a buffer larger than the last-level cache, so that the next run reads its data from memory.
void evictCaches();
// The resident memory f adds at its peak, in bytes: VmHWM after resetting it (writing 5 to
// /proc/self/clear_refs, proc(5)) less VmRSS before, with the heap's free memory first given back
// (glibc's malloc_trim); -1 where /proc does not offer that.
double peakExtraBytes(const std::function<void()>& f);

}  // namespace shadelab
