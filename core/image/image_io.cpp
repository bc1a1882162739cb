#include "core/image/image_io.h"

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/memory_budget.h"

namespace brt {
namespace {

float srgb_to_linear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

bool is_srgb_encoded(const OIIO::ImageSpec& spec) {
  if (spec.format.is_floating_point()) return false;
  const std::string space = spec.get_string_attribute("oiio:ColorSpace", "sRGB");
  return space == "sRGB" || space.empty();
}

}  // namespace

float linear_to_srgb(float v) { return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f; }

Image read_image(const std::string& path) {
  check_input_file(path);
  auto input = OIIO::ImageInput::open(path);
  if (!input) throw Error(path + ": cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) throw Error(path + ": image has no pixels");
  const int channels = spec.nchannels;
  // Checked before any pixel is decoded: a small compressed file can claim 20000^2 pixels.
  check_memory(double(spec.width) * spec.height * (8.0 * channels + 12),
               fmt::format("{} ({} x {} pixels, {} channels)", path, spec.width, spec.height, channels));
  std::vector<float> pixels(static_cast<std::size_t>(spec.width) * spec.height * channels);
  if (!input->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, pixels.data()))
    throw Error(path + ": cannot read pixels (truncated or corrupt?): " + input->geterror());
  input->close();
  const bool linearise = is_srgb_encoded(spec);
  Image image(spec.width, spec.height);
  for (std::size_t p = 0; p < static_cast<std::size_t>(spec.width) * spec.height; ++p)
    for (int c = 0; c < 3; ++c) {
      const float v = pixels[p * channels + (channels >= 3 ? c : 0)];
      image.rgb[p * 3 + c] = linearise ? srgb_to_linear(v) : v;
    }
  check_finite_image(image, path);
  return image;
}

void check_finite_image(const Image& image, const std::string& source) {
  static const char* const kChannel[3] = {"R", "G", "B"};
  for (std::size_t i = 0; i < image.rgb.size(); ++i)
    if (!std::isfinite(image.rgb[i])) {
      const std::size_t pixel = i / 3;
      throw Error(fmt::format("{}: pixel (x={}, y={}) channel {} is {}: expected finite values", source,
                              pixel % image.width, pixel / image.width, kChannel[i % 3],
                              std::isnan(image.rgb[i]) ? "NaN" : "infinite"));
    }
}

namespace {

// RGB pixels of `type` through a temporary file renamed onto `path` when complete.
void write_rgb(const std::string& path, int width, int height, OIIO::TypeDesc type, const void* pixels) {
  TemporaryOutput output(path);
  auto writer = OIIO::ImageOutput::create(output.path());
  if (!writer) throw Error(path + ": cannot write image of this type: " + OIIO::geterror());
  OIIO::ImageSpec spec(width, height, 3, type);
  // OpenImageIO stamps the write time (EXR capDate) unless told otherwise: without it the
  // same pixels give the same bytes.
  spec.attribute("DateTime", "");
  if (!writer->open(output.path(), spec) || !writer->write_image(type, pixels) || !writer->close())
    throw Error(path + ": cannot write image: " + writer->geterror());
  output.commit();
}

}  // namespace

void check_image_format(const std::string& path) {
  if (!OIIO::ImageOutput::create(path))
    throw Error(path + ": cannot write images with extension '" + std::filesystem::path(path).extension().string() +
                "' (expected .exr, .hdr, .png, .tif, ...)");
}

void write_image(const Image& image, const std::string& path) {
  // Always float: HDR values up to 1e5 exceed half's 65504.
  write_rgb(path, image.width, image.height, OIIO::TypeDesc::FLOAT, image.rgb.data());
}

void write_image(const Image& image, const std::string& path, const std::vector<ImageChannel>& extra,
                 const std::vector<std::pair<std::string, std::string>>& attributes) {
  const std::size_t pixels = std::size_t(image.width) * image.height, channels = 3 + extra.size();
  std::vector<float> interleaved(pixels * channels);
  for (std::size_t p = 0; p < pixels; ++p) {
    for (int c = 0; c < 3; ++c) interleaved[p * channels + c] = image.rgb[3 * p + c];
    for (std::size_t e = 0; e < extra.size(); ++e) interleaved[p * channels + 3 + e] = extra[e].values[p];
  }
  TemporaryOutput output(path);
  auto writer = OIIO::ImageOutput::create(output.path());
  if (!writer) throw Error(path + ": cannot write image of this type: " + OIIO::geterror());
  OIIO::ImageSpec spec(image.width, image.height, static_cast<int>(channels), OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"R", "G", "B"};
  for (const ImageChannel& e : extra) spec.channelnames.push_back(e.name);
  spec.attribute("DateTime", "");
  for (const auto& [key, value] : attributes) spec.attribute(key, value);
  if (!writer->open(output.path(), spec) || !writer->write_image(OIIO::TypeDesc::FLOAT, interleaved.data()) ||
      !writer->close())
    throw Error(path + ": cannot write image: " + writer->geterror());
  output.commit();
}

std::vector<float> read_channel(const std::string& path, const std::string& name) {
  check_input_file(path);
  auto input = OIIO::ImageInput::open(path);
  if (!input) throw Error(path + ": cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec spec = input->spec();
  const int channel = spec.channelindex(name);
  if (channel < 0) return {};
  std::vector<float> values(std::size_t(spec.width) * spec.height);
  if (!input->read_image(0, 0, channel, channel + 1, OIIO::TypeDesc::FLOAT, values.data()))
    throw Error(path + ": cannot read channel " + name + " (truncated or corrupt?): " + input->geterror());
  for (std::size_t p = 0; p < values.size(); ++p)
    if (!std::isfinite(values[p]))
      throw Error(fmt::format("{}: channel {} at pixel (x={}, y={}) is not finite", path, name, p % spec.width,
                              p / spec.width));
  return values;
}

std::string read_attribute(const std::string& path, const std::string& name) {
  check_input_file(path);
  auto input = OIIO::ImageInput::open(path);
  if (!input) throw Error(path + ": cannot read image: " + OIIO::geterror());
  return input->spec().get_string_attribute(name);
}

double auto_exposure(const Image& image) {
  double log_sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i + 2 < image.rgb.size(); i += 3) {
    const double y = luminance({image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]});
    if (!(y > 0) || !std::isfinite(y)) continue;
    log_sum += std::log(y + 1e-6);
    ++count;
  }
  return count == 0 ? 1.0 : 0.18 / std::exp(log_sum / static_cast<double>(count));
}

void write_preview(const Image& image, const std::string& path, double exposure) {
  std::vector<unsigned char> bytes(image.rgb.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const float v = std::clamp(static_cast<float>(image.rgb[i] * exposure), 0.0f, 1.0f);
    bytes[i] = static_cast<unsigned char>(std::lround(255.0f * linear_to_srgb(std::isnan(v) ? 0.0f : v)));
  }
  write_rgb(path, image.width, image.height, OIIO::TypeDesc::UINT8, bytes.data());
}

}  // namespace brt
