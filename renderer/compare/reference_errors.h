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
#include "core/image/regions.h"

namespace brt {

struct ReferenceImages {
  std::vector<std::string> paths;  // one or two
  std::vector<Image> images;
};
// Reads them, refusing a size other than width x height (naming the file).
ReferenceImages read_references(const std::vector<std::string>& paths, int width, int height);

// The regions of the first reference (core/image/regions.h; none without the object ids
// and names brt-render writes), read once for the errors and the --versus distances.
std::vector<ImageRegion> reference_regions(const ReferenceImages& references);

// The "error" object of brt-render's JSON: rmse, psnr, relative (against the first),
// and with two references "noise_free" {relative, squared, reference_noise}; "regions":
// per region its pixels, relative error, mean ratio (luminance of the render over the
// first reference's) and noise-free error.
nlohmann::json reference_errors(const Image& render, const ReferenceImages& references,
                                const std::vector<ImageRegion>& regions);

// brt-render --versus OTHER: how far the render lies from another render of the scene (a
// baseline from the method it leaves something out of), over the whole image and per
// region of the references: "relative" = sqrt(sum (OUT - OTHER)^2 / sum R1 R2) (R1 R2: R1^2
// with one reference), and with two references "in_reference_noise", that divided by the
// references' own noise (reference_noise above): a baseline that visibly differs is 3 or more.
// read_versus reads OTHER, refusing a size other than width x height (naming the file).
Image read_versus(const std::string& path, int width, int height);
nlohmann::json versus_render(const Image& render, const std::string& other_path, const Image& other,
                             const ReferenceImages& references, const std::vector<ImageRegion>& regions);

// The channels brt-render adds to its image and the attribute naming their ids.
inline const char* const kObjectIdChannel = "object_id";
inline const char* const kDepthChannel = "Z";
inline const char* const kObjectsAttribute = "brt:objects";

}  // namespace brt
