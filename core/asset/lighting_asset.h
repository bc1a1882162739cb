#pragma once
// SRBF lighting assets: what `brt-compress light` writes and renderers read.
#include <cstdint>
#include <string>

#include "core/asset/asset_file.h"
#include "core/srbf/lobe_set.h"

namespace brt {

// Uniform: an icosphere set. Free: free lobes only (assets written before format 1.2).
// Hybrid: the icosphere set followed by `free_lobes` free lobes.
enum class LobeBasis { Uniform, Free, Hybrid };

// What images need from a fit, against the map (see compressor/light/light_quality.h).
struct LightingErrors {
  double relative_l2 = 0;
  double energy_ratio = 0;
  double irradiance = 0;
  double glossy = 0;
};

struct LightingAsset {
  LobeBasis basis = LobeBasis::Uniform;
  int icosphere_level = -1;
  int free_lobes = 0;
  LobeSet lobes;
  int source_width = 0, source_height = 0;
  LightingErrors errors;
  double uniform_relative_l2_error = 0;
  int sh_order = 0;
  LightingErrors sh_errors;
  std::uint64_t negative_pixels_clamped = 0;
  // The map that was fitted (format 1.5; empty path and crc 0 in older files).
  std::string source_path;
  std::uint32_t source_crc = 0;
  bool has_source() const { return !source_path.empty(); }
};

void write_lighting_asset(const std::string& path, const LightingAsset& lighting, const Provenance& provenance);

// Throws brt::Error naming the file and field when the file is not a valid lighting asset
// (for example lobes[3].bandwidth outside (0, 1e6] or a centre that is not a unit vector).
LightingAsset read_lighting_asset(const std::string& path, Provenance* provenance = nullptr);

}  // namespace brt
