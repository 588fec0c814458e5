#include "report/regime_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace mm::report {
namespace {

double spread(double a, double b) { return std::max(a, b) / std::min(a, b); }

}  // namespace

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::pair<double, int> modal(const std::vector<RegimePoint>& points, double RegimePoint::*field) {
  std::map<double, int> count;
  for (const auto& p : points) ++count[p.*field];
  std::pair<double, int> best{0, 0};
  for (const auto& [v, n] : count)
    if (n > best.second) best = {v, n};
  return best;
}

double variable_value(const RegimePoint& p, const std::string& variable) {
  if (variable == "samples_per_crossing") return p.samples_per_crossing;
  if (variable == "knee_pixels") return p.knee_pixels;
  if (variable == "knee_samples") return p.knee_samples;
  if (variable == "fknee_hz") return p.fknee_hz;
  throw std::invalid_argument("regime: unknown variable " + variable);
}

std::string variable_title(const std::string& variable) {
  if (variable == "samples_per_crossing") return "samples per pixel crossing s = θ_pix · rate / speed";
  if (variable == "knee_pixels") return "pixels per knee period, speed / (f_knee · θ_pix)";
  if (variable == "knee_samples") return "samples per knee period, rate / f_knee";
  if (variable == "fknee_hz") return "f_knee";
  return variable;
}

double point_gain(const RegimePoint& p, const std::string& coarse_space, bool time) {
  const auto it = p.outcomes.find(coarse_space);
  if (it == p.outcomes.end()) return std::nan("");
  return time ? it->second.time_gain : it->second.iteration_gain;
}

double quadratic_r2(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 4) return std::nan("");
  // Normal equations for (a, b, c), centred on the mean of x for conditioning.
  double mx = 0, my = 0;
  const double count = static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) mx += x[i] / count, my += y[i] / count;
  double s[5] = {0, 0, 0, 0, 0}, t[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const double u = x[i] - mx, w = y[i] - my;
    double pw = 1;
    for (int k = 0; k < 5; ++k) s[k] += pw, pw *= u;
    t[0] += w, t[1] += u * w, t[2] += u * u * w;
  }
  double m[3][4] = {{s[0], s[1], s[2], t[0]}, {s[1], s[2], s[3], t[1]}, {s[2], s[3], s[4], t[2]}};
  for (int c = 0; c < 3; ++c) {  // Gauss–Jordan with partial pivoting
    int pivot = c;
    for (int r = c + 1; r < 3; ++r)
      if (std::abs(m[r][c]) > std::abs(m[pivot][c])) pivot = r;
    std::swap(m[c], m[pivot]);
    if (std::abs(m[c][c]) < 1e-300) return std::nan("");
    for (int r = 0; r < 3; ++r) {
      if (r == c) continue;
      const double f = m[r][c] / m[c][c];
      for (int k = c; k < 4; ++k) m[r][k] -= f * m[c][k];
    }
  }
  const double a = m[0][3] / m[0][0], b = m[1][3] / m[1][1], cq = m[2][3] / m[2][2];
  double ss_res = 0, ss_tot = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = x[i] - mx, w = y[i] - my;
    const double e = w - (a + b * u + cq * u * u);
    ss_res += e * e, ss_tot += w * w;
  }
  if (ss_tot <= 1e-20 * count * (1 + my * my)) return std::nan("");  // no spread beyond round-off
  return 1 - ss_res / ss_tot;
}

double explained_fraction(const std::vector<RegimePoint>& points, const std::string& polariser,
                          const std::string& coarse_space, const std::string& variable, bool time) {
  std::vector<double> x, y;
  for (const auto& p : points) {
    if (!polariser.empty() && p.polariser != polariser) continue;
    const double g = point_gain(p, coarse_space, time);
    if (!(g > 0)) continue;
    x.push_back(std::log(variable_value(p, variable)));
    y.push_back(std::log(g));
  }
  return quadratic_r2(x, y);
}

EqualCrossingTest equal_crossing_test(const std::vector<RegimePoint>& points, const std::string& coarse_space) {
  EqualCrossingTest out;
  std::vector<double> pair_ratios;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      const RegimePoint &a = points[i], &b = points[j];
      if (a.polariser != b.polariser || a.fknee_hz != b.fknee_hz) continue;
      if (std::abs(a.samples_per_crossing / b.samples_per_crossing - 1) > 0.01) continue;
      if (a.rate_hz == b.rate_hz && a.speed_deg_s == b.speed_deg_s) continue;
      const double ga = point_gain(a, coarse_space, false), gb = point_gain(b, coarse_space, false);
      if (ga > 0 && gb > 0) pair_ratios.push_back(spread(ga, gb));
    }
  out.pairs = static_cast<int>(pair_ratios.size());
  out.median_pair_ratio = median(pair_ratios);
  // Along s at the fixed speed: the spread of each (polariser, f_knee) curve.
  const double v0 = modal(points, &RegimePoint::speed_deg_s).first;
  std::map<std::pair<std::string, double>, std::vector<double>> curves;
  for (const auto& p : points) {
    const double g = point_gain(p, coarse_space, false);
    if (p.speed_deg_s == v0 && g > 0) curves[{p.polariser, p.fknee_hz}].push_back(g);
  }
  std::vector<double> along;
  for (const auto& [key, g] : curves)
    if (g.size() >= 2) along.push_back(*std::max_element(g.begin(), g.end()) / *std::min_element(g.begin(), g.end()));
  out.median_along_s = median(along);
  return out;
}

std::vector<const RegimePoint*> points_reaching(const std::vector<RegimePoint>& points,
                                                const std::string& coarse_space, double factor) {
  std::vector<const RegimePoint*> out;
  for (const auto& p : points)
    if (point_gain(p, coarse_space, false) >= factor) out.push_back(&p);
  return out;
}

}  // namespace mm::report
