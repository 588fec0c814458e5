#pragma once
// Test-only fault injection for the crash-safety tests (docs/experiments.md,
// "Crash safety"). Compiled in, inert unless MAPMAKER_FAULT_AT or
// MAPMAKER_FAULT_LOG is set in the environment. Every step that writes,
// links, renames or removes an output file or folder calls fault_point()
// first, so the tests can enumerate the steps and fail each one in turn:
//
//   MAPMAKER_FAULT_LOG=FILE       append "N<TAB>STEP<TAB>PATH" for each step N (1, 2, …)
//   MAPMAKER_FAULT_AT=N[:ACTION]  at step N: kill (SIGKILL, the default), stop
//                                 (SIGSTOP, until SIGCONT), enospc or eacces (the
//                                 step fails as if the OS had said so)
//
// Steps are counted per process; under mpirun only process 0 writes.
#include <string>

namespace mm::exp {

// The step about to be taken ("write", "rename", "link", "remove", …) on path:
// returns 0, or the errno the caller must fail the step with. May not return
// (kill), or return only after SIGCONT (stop).
int fault_point(const char* step, const std::string& path);

}  // namespace mm::exp
