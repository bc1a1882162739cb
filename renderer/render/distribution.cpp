#include "renderer/render/distribution.h"

#include <algorithm>

namespace brt {

// Vose's construction: columns of height 1/n, each holding at most two bins.
Distribution1D::Distribution1D(const std::vector<double>& weights)
    : bins_(weights.size()), probability_(weights.size()) {
  for (double w : weights) total_ += w;
  const std::size_t n = weights.size();
  std::vector<double> scaled(n);
  std::vector<std::uint32_t> small, large;
  for (std::uint32_t i = 0; i < n; ++i) {
    probability_[i] = total_ > 0 ? weights[i] / total_ : 0.0;
    bins_[i] = {1.0f, i};
    scaled[i] = probability_[i] * static_cast<double>(n);
    (scaled[i] < 1.0 ? small : large).push_back(i);
  }
  if (total_ <= 0) return;
  while (!small.empty() && !large.empty()) {
    const std::uint32_t s = small.back(), l = large.back();
    small.pop_back();
    bins_[s].keep = static_cast<float>(scaled[s]);
    bins_[s].alias = l;
    scaled[l] -= 1.0 - scaled[s];
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // Leftovers are 1 up to rounding; a zero-weight bin must never be kept.
  for (std::uint32_t i : small) bins_[i].keep = probability_[i] > 0 ? 1.0f : 0.0f;
}

std::size_t Distribution1D::sample(double u, double& offset) const {
  if (size() == 0) {
    offset = 0.5;
    return 0;
  }
  const double scaled = u * static_cast<double>(size());
  const std::size_t column = std::min(size() - 1, static_cast<std::size_t>(scaled));
  const double v = scaled - static_cast<double>(column), keep = bins_[column].keep;
  if (v < keep) {
    offset = v / keep;
    return column;
  }
  offset = std::min((v - keep) / (1.0 - keep), 1.0 - 1e-16);
  return bins_[column].alias;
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
