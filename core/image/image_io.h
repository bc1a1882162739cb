#pragma once
// Image files through OpenImageIO (EXR, HDR, PNG, ...). The only place that includes OIIO.
#include <string>
#include <utility>
#include <vector>

#include "core/image/image.h"

namespace brt {

// Reads any image OpenImageIO understands as linear RGB: grey is replicated, alpha and
// extra channels are dropped, 8/16-bit sRGB-encoded files are linearised.
// Throws brt::Error naming the file on any failure.
// Refuses images with a NaN or infinite value (naming the first pixel and channel): no
// image input of brt has a use for them.
Image read_image(const std::string& path);

// Throws brt::Error naming `source`, the first non-finite pixel and its channel.
void check_finite_image(const Image& image, const std::string& source);

// Writes float RGB to a temporary file renamed onto `path` when complete.
void write_image(const Image& image, const std::string& path);

// Channels beyond RGB (brt-render's `object_id` and `Z`) and string attributes, for formats
// that hold them (EXR).
struct ImageChannel {
  std::string name;
  std::vector<float> values;  // one per pixel
};
void write_image(const Image& image, const std::string& path, const std::vector<ImageChannel>& extra,
                 const std::vector<std::pair<std::string, std::string>>& attributes);
// The named channel of an image file, or empty when it has none.
std::vector<float> read_channel(const std::string& path, const std::string& name);
// The named string attribute of an image file, or empty.
std::string read_attribute(const std::string& path, const std::string& name);

// Throws brt::Error naming the path unless OpenImageIO can write files of its extension:
// checked before any work, so that a bad preview name does not fail after the main output.
void check_image_format(const std::string& path);

// An 8-bit sRGB preview (PNG, JPEG, ...): linear values times `exposure`, clamped to [0, 1].
void write_preview(const Image& image, const std::string& path, double exposure);
// The sRGB encoding of a linear value in [0, 1] (the preview's bytes are 255 times it, rounded).
float linear_to_srgb(float v);

// The exposure that maps the log-average luminance to middle grey 0.18 (Reinhard's key);
// 1 for a black image.
double auto_exposure(const Image& image);

}  // namespace brt
