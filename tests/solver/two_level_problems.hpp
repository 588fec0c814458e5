#pragma once
// The small problems the two-level tests share (tiny_problem.hpp's operators
// with M_BD, and Z_S where it is the point).
#include <vector>

#include "solver/block_diagonal.hpp"
#include "solver/coarse_space.hpp"
#include "tiny_problem.hpp"

namespace mm::test {

// Several intervals, I Q U, so that Z_S has several columns (four).
struct FourIntervals {
  TinyProblem pb{{300, 250, 400, 350}, 40, 3, 24};
  PixelBlocks blocks = PixelBlocks::accumulate(*pb.pointing, *pb.noise);
  BlockDiagonal bd = BlockDiagonal::from(blocks);
};

// One stationary interval swept slowly (20 samples per pixel, 300 pixels,
// I Q U): Z_S is the I monopole 1_I, which 1/f noise leaves almost unseen
// (A 1_I ≈ 0). The small-scale twin of the paper-size stalls.
struct MonopoleProblem {
  TinyProblem pb{{40000}, 300, 3, 500, 1, 0, 11, 20};
  PixelBlocks blocks = PixelBlocks::accumulate(*pb.pointing, *pb.noise);
  BlockDiagonal bd = BlockDiagonal::from(blocks);
  CoarseSpace z = CoarseSpace::a_priori(*pb.pointing, *pb.noise, 1);
  std::vector<double> b = random_vector(pb.a->rows(), 3);
};

}  // namespace mm::test
