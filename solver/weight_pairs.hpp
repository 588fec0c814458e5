#pragma once
// The distinct (cos 2ψ, sin 2ψ) pairs of a pointing's samples, in order of
// first appearance, up to Pointing::kMaxWeightPairs: what P's 1-byte weight
// index points into (pointing.hpp). Pairs are told apart by their bits, not by
// ==, so that the table returns exactly the doubles it was given (−0.0
// included) and tabled products are bit for bit the dense ones.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

namespace mm {

class WeightPairs {
 public:
  explicit WeightPairs(std::size_t capacity) : capacity_(capacity) {}

  // The pair's index, added if new; nothing once the table is full and the pair is new.
  std::optional<uint8_t> index_of(const std::array<double, 2>& w) {
    Bits b;
    std::memcpy(b.data(), w.data(), sizeof b);
    if (last_ >= seen_.size() || seen_[last_] != b) {  // runs of one pair are the rule: the last one first
      last_ = static_cast<std::size_t>(std::find(seen_.begin(), seen_.end(), b) - seen_.begin());
      if (last_ == seen_.size()) {
        if (seen_.size() == capacity_) return std::nullopt;
        seen_.push_back(b);
      }
    }
    return static_cast<uint8_t>(last_);
  }
  std::size_t size() const { return seen_.size(); }
  // (size() × 2) the pairs' doubles.
  std::vector<double> values() const {
    std::vector<double> v(2 * seen_.size());
    if (!v.empty()) std::memcpy(v.data(), seen_.data(), sizeof(double) * v.size());
    return v;
  }

 private:
  using Bits = std::array<uint64_t, 2>;
  std::size_t capacity_;
  std::vector<Bits> seen_;
  std::size_t last_ = 0;
};

}  // namespace mm
