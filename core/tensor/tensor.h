#pragma once
// A dense tensor of order 1..5: float storage in C order (last index fastest), the layout
// of C-ordered NumPy arrays.
#include <cstddef>
#include <string>
#include <vector>

namespace brt {

constexpr int kMaxTensorOrder = 5;

class Tensor {
 public:
  Tensor() = default;
  // Zeros of the given shape; throws brt::Error for an order outside 1..5 or a zero extent.
  explicit Tensor(std::vector<std::size_t> shape);

  int order() const { return static_cast<int>(shape_.size()); }
  const std::vector<std::size_t>& shape() const { return shape_; }
  std::size_t dim(int mode) const { return shape_[mode]; }
  std::size_t size() const { return values_.size(); }

  float* data() { return values_.data(); }
  const float* data() const { return values_.data(); }
  float& operator[](std::size_t i) { return values_[i]; }
  float operator[](std::size_t i) const { return values_[i]; }

  // Flat position of a multi-index (index[mode] < dim(mode)).
  std::size_t offset(const std::size_t* index) const;

  // Elements before / after `mode` in C order: the tensor is a (outer, dim(mode), inner)
  // array for any mode.
  std::size_t outer(int mode) const;
  std::size_t inner(int mode) const;

  double squared_norm() const;  // accumulated in double

 private:
  std::vector<std::size_t> shape_;
  std::vector<float> values_;
};

std::string shape_text(const std::vector<std::size_t>& shape);  // "81x81x64"

}  // namespace brt
