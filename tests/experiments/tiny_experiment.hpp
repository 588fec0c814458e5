#pragma once
// A scratch folder holding tiny.yaml: a grid of 24 lines × 2 passes at nside
// 32, I, Q, U, λ_T 128, swept over two knee frequencies (a run takes well
// under a second). The binary's end-to-end tests start from it.
#include <fstream>
#include <string>

#include "run_mapmaker.hpp"

namespace mm::test {

// tiny.yaml's text: its name, seed, scan and sky, then `solver: SOLVER` and
// the lines of `rest` (other sections, a sweep). Other fixtures write their
// own variants with it (sky_release_test.cpp, problem_export_test.cpp).
inline std::string tiny_yaml(const std::string& solver, const std::string& rest) {
  return "name: tiny\n"
         "seed: 5\n"
         "scan: {nside: 32, polariser: fast, grid: {lines: 24, passes: 2}}\n"
         "sky: {nside: 32, cl_file: " MAPMAKER_SOURCE_ROOT "/data/FFP10_wdipole_lensedCls.dat}\n"
         "solver: " + solver + "\n" + rest;
}

class TinyExperimentTest : public ScratchDirTest {
 protected:
  explicit TinyExperimentTest(std::string prefix) : ScratchDirTest(std::move(prefix)) {}
  void SetUp() override {
    ScratchDirTest::SetUp();
    std::ofstream(dir_ / "tiny.yaml") << tiny_yaml("{lambda_t: 128}", "sweep:\n  noise.fknee_hz: [0.5, 1.0]\n");
  }
};

}  // namespace mm::test
