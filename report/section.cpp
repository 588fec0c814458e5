#include "report/section.hpp"

#include <cmath>
#include <cstdio>

namespace mm::report {

std::string to_string(Verdict v) {
  switch (v) {
    case Verdict::reproduced: return "reproduced";
    case Verdict::partly: return "partly reproduced";
    case Verdict::not_reproduced: return "not reproduced";
    case Verdict::not_run: return "not run";
  }
  return "?";
}

Verdict factor_verdict(double measured, double paper) {
  if (std::isnan(measured)) return Verdict::not_run;
  if (measured >= 0.8 * paper) return Verdict::reproduced;
  if (measured >= 1.2) return Verdict::partly;
  return Verdict::not_reproduced;
}

const char* const kSetupRule =
    "Rule: reproduced when the a posteriori speed-up with its set-up reaches 1.6× (80 % of 2×) and the a priori "
    "one exceeds 1×; partly when both exceed 1× (each pays back its set-up) but the a posteriori one is below "
    "1.6×; not reproduced when either set-up is not paid back.";

Verdict setup_verdict(double a_posteriori, double a_priori) {
  if (std::isnan(a_posteriori) || std::isnan(a_priori)) return Verdict::not_run;
  if (a_posteriori >= 1.6 && a_priori > 1) return Verdict::reproduced;
  if (a_posteriori > 1 && a_priori > 1) return Verdict::partly;
  return Verdict::not_reproduced;
}

std::string md_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  auto line = [](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (const auto& c : cells) s += " " + c + " |";
    return s + "\n";
  };
  std::string s = line(header) + "|";
  for (std::size_t i = 0; i < header.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& r : rows) s += line(r);
  return s;
}

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string sci(double v) {
  if (std::isnan(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string ratio(double v) { return std::isnan(v) ? "–" : fixed(v, 2) + "×"; }

}  // namespace mm::report
