#pragma once
// NumPy .npy files (format versions 1.0, 2.0, 3.0), the interchange format for tensors:
// little-endian float32 ('<f4') or float64 ('<f8'), C order, order 1..5. float64 is
// converted to float32 on reading; files are always written as float32, version 1.0.
#include <string>

#include "core/tensor/tensor.h"

namespace brt {

// Throws brt::Error naming the file and what was wrong: bad magic, malformed header,
// Fortran order, an unsupported dtype, or a data size that does not match the shape.
Tensor read_npy(const std::string& path);

// Written to a temporary file renamed onto `path` when complete.
void write_npy(const Tensor& tensor, const std::string& path);

}  // namespace brt
