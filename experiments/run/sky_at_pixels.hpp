#pragma once
// The input sky's values at the pixels a process's share of the scan sees.
// Under MPI only the first process synthesises and holds the sky maps: every
// process held them before (3 × 12 nside² doubles, 75 MB at nside 512, with
// the a_lm beside them while they are made), a part that did not shrink
// with the process count (issue 17).
#include <cstdint>
#include <span>
#include <vector>

#include "sim/cmb_sky.hpp"
#include "solver/communicator.hpp"

namespace mm::exp {

// Which processes hold a run's sky maps.
enum class SkyHolders { every_process, first_process };

// (pixels × n_stokes): I, or I Q U, of the maps at each of `pixels` (HEALPix
// indices at the maps' nside). every_process: read from this process's maps.
// first_process: collective, and only process 0's maps are read (the others'
// may be empty). Each process in turn sends its pixels to all, in chunks of
// 65,536, and process 0 sends back their values, so that no process holds
// another's pixel list whole: a transient of 2 MiB at I Q U.
std::vector<double> sky_at_pixels(const sim::SkyMaps& maps, SkyHolders holders, std::span<const int64_t> pixels,
                                  int n_stokes, const Communicator& comm);

}  // namespace mm::exp
