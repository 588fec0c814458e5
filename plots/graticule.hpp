#pragma once
// The graticule of a map plot as gnuplot script text: meridians and parallels
// every 30° on the full sky (plus the projection's outline), labelled in
// degrees; on a patch, a grid at a round step giving about four to eight lines
// each way, labelled on the axes.
#include <string>

#include "plots/map_projection.hpp"

namespace mm::plots {

// A round graticule step (degrees) for a span of span_deg: 0.1, 0.2, 0.5, 1, 2, 5, 10, 15 or 30.
double graticule_step_deg(double span_deg);

// Script lines defining the datablock $graticule (lines in plane coordinates,
// blank-line separated) and its labels; the caller plots $graticule.
std::string graticule_script(const MapProjection& projection);

// The plot clause that draws $graticule over the map.
inline constexpr const char* graticule_plot_clause = "$graticule with lines lc rgb '#70202020' lw 0.8 notitle";

}  // namespace mm::plots
