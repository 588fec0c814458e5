#pragma once
// The `mapmaker` command line: parses arguments and dispatches to the runner.
// Exit codes: 0 success, 1 failure while running, 2 bad usage or bad spec.
#include <string>
#include <vector>

#include "solver/communicator.hpp"

namespace mm::exp {

// comm: the processes running the command together (under mpirun); every one
// parses and checks the same file, so a bad spec fails all of them with one
// message (printed by process 0); an error met by only some processes ends
// them all through comm.abort, never a hang.
int cli_main(const std::vector<std::string>& args, const Communicator& comm);

}  // namespace mm::exp
