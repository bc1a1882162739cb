#pragma once
// brt-render --reference: a render's error against one ground truth, or, given two
// independent ones (renders at different seeds), its error against the converged image with
// the references' own noise taken out (core/image/metrics.h noise_free_error), over the
// whole image and per region (core/image/regions.h) when the first reference has the
// `object_id` channel and object names brt-render writes.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "core/image/image.h"

namespace brt {

struct ReferenceImages {
  std::vector<std::string> paths;  // one or two
  std::vector<Image> images;
};
// Reads them, refusing a size other than width x height (naming the file).
ReferenceImages read_references(const std::vector<std::string>& paths, int width, int height);

// The "error" object of brt-render's JSON: rmse, psnr, relative (against the first),
// and with two references "noise_free" {relative, squared, reference_noise}; "regions":
// per region its pixels, relative error, mean ratio (luminance of the render over the
// first reference's) and noise-free error.
nlohmann::json reference_errors(const Image& render, const ReferenceImages& references);

// The channels brt-render adds to its image and the attribute naming their ids.
inline const char* const kObjectIdChannel = "object_id";
inline const char* const kDepthChannel = "Z";
inline const char* const kObjectsAttribute = "brt:objects";

}  // namespace brt
