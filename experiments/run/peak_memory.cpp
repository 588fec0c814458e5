#include "experiments/run/peak_memory.hpp"

#include <fstream>
#include <sstream>
#include <string>

namespace mm::exp {

bool reset_peak_rss() {
  std::ofstream f("/proc/self/clear_refs");
  f << "5";  // 5: reset the peak RSS (Documentation/filesystems/proc.rst)
  f.flush();
  return static_cast<bool>(f);
}

namespace {
// The value of one "Key:  N kB" line of /proc/self/status, in bytes.
double status_bytes(const std::string& key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key, 0) == 0) {
      std::istringstream in(line.substr(key.size()));
      double kib = 0;
      in >> kib;
      return kib * 1024.0;
    }
  return 0;
}
}  // namespace

double peak_rss_bytes() { return status_bytes("VmHWM:"); }

double file_rss_bytes() { return status_bytes("RssFile:"); }

}  // namespace mm::exp
