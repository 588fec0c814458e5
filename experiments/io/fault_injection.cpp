#include "experiments/io/fault_injection.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace mm::exp {

namespace {

struct FaultPlan {
  long at = 0;             // the step to fail, 0: none
  std::string action;      // kill | stop | enospc | eacces
  const char* log = nullptr;
};

FaultPlan read_plan() {
  FaultPlan plan;
  plan.log = std::getenv("MAPMAKER_FAULT_LOG");
  if (const char* at = std::getenv("MAPMAKER_FAULT_AT"); at && *at) {
    char* end = nullptr;
    plan.at = std::strtol(at, &end, 10);
    plan.action = (end && *end == ':') ? std::string(end + 1) : "kill";
  }
  return plan;
}

}  // namespace

int fault_point(const char* step, const std::string& path) {
  static const FaultPlan plan = read_plan();
  static long count = 0;
  if (plan.at == 0 && !plan.log) return 0;
  ++count;
  if (plan.log)
    if (FILE* f = std::fopen(plan.log, "a")) {
      std::fprintf(f, "%ld\t%s\t%s\n", count, step, path.c_str());
      std::fclose(f);
    }
  if (count != plan.at) return 0;
  if (plan.action == "enospc") return ENOSPC;
  if (plan.action == "eacces") return EACCES;
  if (plan.action == "stop") {
    ::raise(SIGSTOP);
    return 0;
  }
  ::raise(SIGKILL);  // a kill at this step: nothing after it runs, no destructor, no clean-up
  return 0;
}

}  // namespace mm::exp
