// Entry point of build/bin/mapmaker; all logic lives in cli.cpp.
#include <string>
#include <vector>

#include "experiments/cli.hpp"

int main(int argc, char** argv) { return mm::exp::cli_main(std::vector<std::string>(argv + 1, argv + argc)); }
