#include "experiments/run/build_commit.hpp"

// Generated at every build (cmake/WriteCommit.cmake); only this file
// recompiles when the commit changes.
#include "mapmaker_commit.hpp"

namespace mm::exp {

const char* build_commit() { return MAPMAKER_COMMIT; }

}  // namespace mm::exp
