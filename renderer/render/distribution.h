#pragma once
// Piecewise-constant distributions for importance sampling: 1D over n bins, and 2D as a
// marginal over rows times a conditional over columns. Bins are drawn in constant time
// with Walker's alias method (a binary search over the CDF was 12 % of a sky render).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace brt {

class Distribution1D {
 public:
  Distribution1D() = default;
  // Weights must be finite and non-negative; all zero gives an empty distribution.
  explicit Distribution1D(const std::vector<double>& weights);

  bool empty() const { return total_ <= 0; }
  double total() const { return total_; }
  std::size_t size() const { return bins_.size(); }
  // Bin chosen for u in [0, 1) and a uniform offset in [0, 1) within it (also from u).
  std::size_t sample(double u, double& offset) const;
  double probability(std::size_t bin) const { return probability_[bin]; }

 private:
  // A draw reads one 8-byte record (the tables of a sky map exceed the caches and are
  // read at random); the probabilities are only read for densities.
  struct Bin {
    float keep;  // chance that column i yields bin i rather than its alias
    std::uint32_t alias;
  };
  std::vector<Bin> bins_;
  std::vector<double> probability_;  // normalised weights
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
