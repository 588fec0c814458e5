#pragma once
// The `mapmaker` command line: parses arguments and dispatches to the runner.
// Exit codes: 0 success, 1 failure while running, 2 bad usage or bad spec.
#include <string>
#include <vector>

namespace mm::exp {

int cli_main(const std::vector<std::string>& args);

}  // namespace mm::exp
