#pragma once
// Compressed tensor assets: what `brt-compress tensor` writes and `decompress` reads.
#include <string>

#include "core/asset/asset_file.h"
#include "core/tensor/clustered_tucker.h"

namespace brt {

struct TensorAsset {
  ClusteredTucker model;
  double relative_error = 0;
  double psnr_db = 0;
  int max_terms = 1;
  double threshold = 0;
};

void write_tensor_asset(const std::string& path, const TensorAsset& asset, const Provenance& provenance);

// Throws brt::Error naming the file and the inconsistent field.
TensorAsset read_tensor_asset(const std::string& path, Provenance* provenance = nullptr);

}  // namespace brt
