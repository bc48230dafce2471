#pragma once
// This process's resident memory, read from /proc (Linux): what render_bench's long loop and
// the render suite's leak check (RenderMemory.LongLoopDoesNotGrow) watch.
#include <fstream>
#include <string>

namespace hnbv::bench {

/// VmRSS of this process, KiB; −1 when /proc/self/status cannot be read.
inline long rssKiB() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

}  // namespace hnbv::bench
