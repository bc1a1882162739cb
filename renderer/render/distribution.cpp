#include "renderer/render/distribution.h"

#include <algorithm>

namespace brt {

// Vose's construction: columns of height 1/n, each holding at most two bins.
Distribution1D::Distribution1D(const std::vector<double>& weights)
    : probability_(weights.size(), 0.0), keep_(weights.size(), 1.0), alias_(weights.size()) {
  for (double w : weights) total_ += w;
  if (total_ <= 0) return;
  const std::size_t n = weights.size();
  std::vector<double> scaled(n);
  std::vector<std::size_t> small, large;
  for (std::size_t i = 0; i < n; ++i) {
    probability_[i] = weights[i] / total_;
    scaled[i] = probability_[i] * static_cast<double>(n);
    alias_[i] = i;
    (scaled[i] < 1.0 ? small : large).push_back(i);
  }
  while (!small.empty() && !large.empty()) {
    const std::size_t s = small.back(), l = large.back();
    small.pop_back();
    keep_[s] = scaled[s];
    alias_[s] = l;
    scaled[l] -= 1.0 - scaled[s];
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // Leftovers are 1 up to rounding; a zero-weight bin must never be kept.
  for (std::size_t i : small) keep_[i] = probability_[i] > 0 ? 1.0 : 0.0;
  for (std::size_t i : large) keep_[i] = 1.0;
}

std::size_t Distribution1D::sample(double u, double& offset) const {
  const double scaled = u * static_cast<double>(size());
  const std::size_t column = std::min(size() - 1, static_cast<std::size_t>(scaled));
  const double v = scaled - static_cast<double>(column);
  if (v < keep_[column]) {
    offset = v / keep_[column];
    return column;
  }
  offset = std::min((v - keep_[column]) / (1.0 - keep_[column]), 1.0 - 1e-16);
  return alias_[column];
}

Distribution2D::Distribution2D(const std::vector<double>& weights, int width, int height) {
  std::vector<double> row_totals(height);
  for (int y = 0; y < height; ++y) {
    rows_.emplace_back(std::vector<double>(weights.begin() + static_cast<std::ptrdiff_t>(y) * width,
                                           weights.begin() + static_cast<std::ptrdiff_t>(y + 1) * width));
    row_totals[y] = rows_.back().total();
  }
  marginal_ = Distribution1D(row_totals);
}

void Distribution2D::sample(double u1, double u2, int& x, int& y, double& ox, double& oy) const {
  y = static_cast<int>(marginal_.sample(u1, oy));
  x = static_cast<int>(rows_[y].sample(u2, ox));
}

double Distribution2D::probability(int x, int y) const {
  if (rows_[y].empty()) return 0;
  return marginal_.probability(y) * rows_[y].probability(x);
}

}  // namespace brt
