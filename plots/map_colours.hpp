#pragma once
// The colours of a map plot: two perceptual palettes (lightness changing
// steadily, no rainbow bands that invent features), the grey of unobserved
// pixels, and colour-bar ticks that always number several.
#include <string>
#include <vector>

namespace mm::plots {

enum class Palette {
  diverging,   // temperature, Q, U, residuals: dark blue → pale cream at the centre → dark red
  sequential,  // hits: dark violet → blue → green → yellow, lightness rising with the value
};

// gnuplot's `set palette defined (…)` line for palette.
std::string palette_command(Palette palette);

// Grey level (0–255, #bdbdbd) of unobserved (UNSEEN, NaN) pixels inside the projection.
inline constexpr int unseen_grey_level = 0xbd;

// Colour-bar tick values within [lo, hi]: up to max_ticks round numbers (1, 2,
// 2.5 or 5 × 10^k apart, the closest that fit) on a linear scale; on a log
// scale (lo > 0) decades, else 1-2-5, 1-2-3-5 or 1…9 per decade, the first
// giving four ticks within max_ticks, else round linear steps. max_ticks
// follows the bar's height, so that labels do not overlap on a short bar.
std::vector<double> colourbar_ticks(double lo, double hi, bool log_scale, std::size_t max_ticks = 8);

// gnuplot's `set cbtics (…)` line for ticks, labelled in %g.
std::string cbtics_command(const std::vector<double>& ticks);

}  // namespace mm::plots
