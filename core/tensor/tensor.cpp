#include "core/tensor/tensor.h"

#include <string>

#include "core/util/error.h"

namespace brt {

Tensor::Tensor(std::vector<std::size_t> shape) : shape_(std::move(shape)) {
  if (shape_.empty() || static_cast<int>(shape_.size()) > kMaxTensorOrder)
    throw Error("tensor of order " + std::to_string(shape_.size()) + ": expected order 1..5");
  std::size_t count = 1;
  for (const std::size_t d : shape_) {
    if (d == 0) throw Error("tensor shape " + shape_text(shape_) + ": every extent must be at least 1");
    count *= d;
  }
  values_.assign(count, 0.0f);
}

std::size_t Tensor::offset(const std::size_t* index) const {
  std::size_t position = 0;
  for (std::size_t m = 0; m < shape_.size(); ++m) position = position * shape_[m] + index[m];
  return position;
}

std::size_t Tensor::outer(int mode) const {
  std::size_t n = 1;
  for (int m = 0; m < mode; ++m) n *= shape_[m];
  return n;
}

std::size_t Tensor::inner(int mode) const {
  std::size_t n = 1;
  for (int m = mode + 1; m < order(); ++m) n *= shape_[m];
  return n;
}

double Tensor::squared_norm() const {
  double sum = 0;
  for (const float v : values_) sum += double(v) * v;
  return sum;
}

std::string shape_text(const std::vector<std::size_t>& shape) {
  std::string text;
  for (std::size_t m = 0; m < shape.size(); ++m) text += (m ? "x" : "") + std::to_string(shape[m]);
  return text;
}

}  // namespace brt
