#ifndef COOP_EXPLORE_TEST_BENCH_BENCH_MACHINE_H_
#define COOP_EXPLORE_TEST_BENCH_BENCH_MACHINE_H_

// What the wavefront, planner and strategies benchmarks note about the machine, and the clock
// they time with.
#include <ctime>
#include <fstream>
#include <string>

namespace coop_explore {
namespace bench {

// CPU time of this (single-threaded) process in ms: what the code costs on one core, little
// inflated by other load on the machine.
inline double CpuMs() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

inline std::string CpuModel() {
  std::ifstream cpu("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

inline double LoadAverage1Min() {
  double load = -1.0;
  std::ifstream("/proc/loadavg") >> load;
  return load;
}

}  // namespace bench
}  // namespace coop_explore

#endif  // COOP_EXPLORE_TEST_BENCH_BENCH_MACHINE_H_
