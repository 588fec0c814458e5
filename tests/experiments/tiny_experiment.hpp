#pragma once
// A scratch folder holding tiny.yaml: a grid of 24 lines × 2 passes at nside
// 32, I, Q, U, λ_T 128, swept over two knee frequencies (a run takes well
// under a second). The binary's end-to-end tests start from it.
#include <fstream>
#include <string>

#include "run_mapmaker.hpp"

namespace mm::test {

class TinyExperimentTest : public ScratchDirTest {
 protected:
  explicit TinyExperimentTest(std::string prefix) : ScratchDirTest(std::move(prefix)) {}
  void SetUp() override {
    ScratchDirTest::SetUp();
    std::ofstream(dir_ / "tiny.yaml") << "name: tiny\n"
                                         "seed: 5\n"
                                         "scan: {nside: 32, polariser: fast, grid: {lines: 24, passes: 2}}\n"
                                         "sky: {nside: 32, cl_file: " MAPMAKER_SOURCE_ROOT "/data/FFP10_wdipole_lensedCls.dat}\n"
                                         "solver: {lambda_t: 128}\n"
                                         "sweep:\n  noise.fknee_hz: [0.5, 1.0]\n";
  }
};

}  // namespace mm::test
