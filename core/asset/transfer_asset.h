#pragma once
// Macro-scale radiance transfer assets: what `brt-compress transfer` writes and the BRT
// plugin reads. Per object the compressed transfer (rows: channel-major 3 x light basis,
// columns: the uniform SRBF lobes, slices: vertices) and what it belongs to, so that a
// renderer can refuse a transfer made for another mesh or material.
#include <string>
#include <vector>

#include "core/asset/tensor_asset.h"

namespace brt {

struct TransferObjectAsset {
  std::string name;
  std::uint32_t vertex_count = 0, mesh_crc = 0;
  double tile_size = 0;
  std::string material;  // the material asset as the scene names it, or "lambert"
  std::uint32_t material_crc = 0;
  std::vector<std::uint32_t> light_basis_offsets;
  std::uint32_t light_basis_size = 0;
  TensorAsset model;
  double projection_error = 0, compression_error = 0;
  // What else the transfer depends on (format 1.5; has_dependencies false in older files):
  // the uvs and normals as the scene gives them (CRC-32 of the float arrays) and, for
  // Lambert objects, the albedo.
  bool has_dependencies = false;
  std::uint32_t uv_crc = 0, normal_crc = 0;
  std::vector<double> albedo;
};

struct TransferAsset {
  int srbf_level = 0;
  double srbf_bandwidth = 0;
  int directions = 0, bounce_directions = 0, bounces = 0;
  // The lowest order summed (format 1.6): 0 the direct light and the bounces, 1 the bounces
  // only (brt-compress transfer --indirect: the light traced sharp lights leave out).
  int first_order = 0;
  // False (format 1.7; older files true) when the precompute let no light through the holes
  // of VOTF materials (transfer --no-meso-visibility): a renderer tracing part of the light
  // itself follows the same rule.
  bool meso_visibility = true;
  std::vector<TransferObjectAsset> objects;
};

void write_transfer_asset(const std::string& path, const TransferAsset& transfer, const Provenance& provenance);
// Throws brt::Error naming the file and field when a model disagrees with its object.
TransferAsset read_transfer_asset(const std::string& path, Provenance* provenance = nullptr);

}  // namespace brt
