#pragma once
// Piecewise-constant distributions for importance sampling: 1D over n bins, and 2D as a
// marginal over rows times a conditional over columns.
#include <cstddef>
#include <vector>

namespace brt {

class Distribution1D {
 public:
  Distribution1D() = default;
  // Weights must be finite and non-negative; all zero gives an empty distribution.
  explicit Distribution1D(const std::vector<double>& weights);

  bool empty() const { return total_ <= 0; }
  double total() const { return total_; }
  std::size_t size() const { return cdf_.empty() ? 0 : cdf_.size() - 1; }
  // Bin chosen for u in [0, 1) and the remaining uniform offset within it.
  std::size_t sample(double u, double& offset) const;
  double probability(std::size_t bin) const { return (cdf_[bin + 1] - cdf_[bin]); }

 private:
  std::vector<double> cdf_;  // normalised, cdf_[0] = 0, cdf_.back() = 1
  double total_ = 0;
};

class Distribution2D {
 public:
  Distribution2D() = default;
  // weights: row-major, width * height.
  Distribution2D(const std::vector<double>& weights, int width, int height);

  bool empty() const { return marginal_.empty(); }
  // Cell (x, y) and offsets within it for two uniform numbers.
  void sample(double u1, double u2, int& x, int& y, double& ox, double& oy) const;
  double probability(int x, int y) const;

 private:
  std::vector<Distribution1D> rows_;
  Distribution1D marginal_;
};

}  // namespace brt
