#include "renderer/render/distribution.h"

#include <algorithm>

namespace brt {

Distribution1D::Distribution1D(const std::vector<double>& weights) : cdf_(weights.size() + 1, 0.0) {
  for (std::size_t i = 0; i < weights.size(); ++i) cdf_[i + 1] = cdf_[i] + weights[i];
  total_ = cdf_.back();
  if (total_ > 0)
    for (double& c : cdf_) c /= total_;
  cdf_.back() = 1.0;
}

std::size_t Distribution1D::sample(double u, double& offset) const {
  // The last bin whose cdf start is <= u; zero-weight bins are never chosen.
  const auto it = std::upper_bound(cdf_.begin(), cdf_.end() - 1, u);
  std::size_t bin = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - cdf_.begin() - 1));
  while (bin + 1 < size() && probability(bin) == 0) ++bin;
  const double p = probability(bin);
  offset = p > 0 ? std::clamp((u - cdf_[bin]) / p, 0.0, 1.0 - 1e-16) : 0.5;
  return bin;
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
