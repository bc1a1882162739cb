// Bonn UBO2014 DFMF BTF files: per colour channel a factorisation U * SxV^T of the matrix
// whose rows are (light, view) pairs and whose columns are texels. Layout (little endian):
//   "!DFMF08FCR"
//   meta:   u32 size (bytes of the meta block, this field included), u32 version,
//           char[80] measurement setup, char[80] image sensor, char[80] light source,
//           f32 pixels per mm, f32[3] RGB scale factor,
//           version > 1: u32 cosine flag; version > 2: u32 n, char[n] XML;
//           version > 3: u32 channels, per channel u32 n, char[n] name
//   views:  u32 V, per view f32 theta, f32 phi (radians), u32 L, L x (f32 theta, f32 phi)
//   u32 width, u32 height, u32 rotations, rotations x f32[9]
//   u32 components, i32 colour model, f32[3] colour mean, f32[9] colour transform (row major)
//   per channel: u8 scalar size (2: half, 4: float), u32 components, u32 rows (= L V),
//                u32 cols (= width height), S[components], U[rows][components],
//                SxV[cols][components]
// Row index = light + L * view, column index = x + width * y (texels row by row, x
// fastest); value(c) = U_c[row] . SxV_c[col]. The texel order is that of the University of
// Bonn's own reader, btflib (decode_dfmf_texture reshapes a column into [width, height] and
// transposes; decode_dfmf_texel indexes sub2ind([w, h], x, y)); its 2014 texel decoder
// used y + height * x, which its texture decoder contradicts. No format document states it.
#include <Imath/half.h>
#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "compressor/dataset/importers.h"
#include "core/image/image_io.h"
#include "core/math/constants.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace brt {
namespace {

class Reader {
 public:
  Reader(const std::string& path) : path_((check_input_file(path), path)), in_(path, std::ios::binary) {
    if (!in_) throw Error(path + ": cannot open");
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
    in_.seekg(0);
  }
  template <typename T>
  T read(const char* field) {
    T v;
    bytes(&v, sizeof v, field);
    return v;
  }
  void bytes(void* out, std::uint64_t n, const char* field) {
    if (position() + n > size_)
      throw Error(fmt::format("{}: truncated at byte {} while reading {} ({} bytes needed, the file has {})", path_,
                              position(), field, n, size_));
    in_.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
  }
  void skip(std::uint64_t n, const char* field) {
    if (position() + n > size_) throw Error(fmt::format("{}: truncated while skipping {}", path_, field));
    in_.seekg(static_cast<std::streamoff>(n), std::ios::cur);
  }
  std::uint64_t position() { return static_cast<std::uint64_t>(in_.tellg()); }
  // Counts that size arrays are checked against what is left of the file.
  std::uint32_t count(const char* field, std::uint64_t bytes_per_item) {
    const auto n = read<std::uint32_t>(field);
    if (static_cast<double>(n) * bytes_per_item > static_cast<double>(size_ - position()))
      throw Error(fmt::format("{}: {} = {} does not fit in the rest of the file", path_, field, n));
    return n;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

std::vector<float> read_scalars(Reader& r, std::uint64_t n, int scalar_size, const char* field) {
  std::vector<float> out(n);
  if (scalar_size == 4) {
    r.bytes(out.data(), n * 4, field);
  } else {
    std::vector<std::uint16_t> h(n);
    r.bytes(h.data(), n * 2, field);
    for (std::uint64_t i = 0; i < n; ++i) {
      half value;
      value.setBits(h[i]);
      out[i] = static_cast<float>(value);
    }
  }
  return out;
}

// The decorrelated channels back to RGB (Bonn's colour models 0: RGB, 1: YUV, 3: PCA,
// 4: YCoCg, 12: log RGB).
Rgb to_rgb(const float c[3], int model, const float mean[3], const float transform[9], const std::string& path) {
  switch (model) {
    case 0:
      return {c[0], c[1], c[2]};
    case 1:
      return {c[0] + 1.13983 * c[2], c[0] - 0.39465 * c[1] - 0.5806 * c[2], c[0] + 2.03211 * c[1]};
    case 3: {
      double out[3];
      for (int j = 0; j < 3; ++j)
        out[j] = c[0] * transform[0 * 3 + j] + c[1] * transform[1 * 3 + j] + c[2] * transform[2 * 3 + j] + mean[j];
      return {out[0], out[1], out[2]};
    }
    case 4:
      return {c[0] + c[1] - c[2], c[0] + c[2], c[0] - c[1] - c[2]};
    case 12:
      return {std::exp(c[0]) - 1e-5, std::exp(c[1]) - 1e-5, std::exp(c[2]) - 1e-5};
    default:
      throw Error(fmt::format("{}: colour model {} is not supported (0, 1, 3, 4 and 12 are)", path, model));
  }
}

}  // namespace

MesoDataset import_dfmf(const std::string& path) {
  Reader r(path);
  char signature[10];
  r.bytes(signature, 10, "the signature");
  if (std::memcmp(signature, "!DFMF08FCR", 10) != 0)
    throw Error(fmt::format("{}: bad signature '{}', expected '!DFMF08FCR' (only the DFMF format is supported)", path,
                            std::string(signature, 10)));
  // Meta block.
  const std::uint64_t meta_start = r.position();
  const auto meta_size = r.read<std::uint32_t>("meta.size");
  const auto version = r.read<std::uint32_t>("meta.version");
  r.skip(240, "meta.descriptions");
  r.read<float>("meta.ppmm");
  float scale[3];
  r.bytes(scale, sizeof scale, "meta.rgb_scale_factor");
  bool cosine = false;
  if (version > 1) cosine = r.read<std::uint32_t>("meta.cosine_flag") != 0;
  if (version > 2) r.skip(r.count("meta.xml_size", 1), "meta.xml");
  int channels = 3;
  if (version > 3) {
    channels = static_cast<int>(r.count("meta.channels", 4));
    for (int c = 0; c < channels; ++c) r.skip(r.count("meta.channel_name size", 1), "meta.channel_name");
  }
  if (r.position() != meta_start + meta_size)
    throw Error(fmt::format("{}: meta.size is {} but the meta block holds {} bytes", path, meta_size,
                            r.position() - meta_start));
  if (channels != 3) throw Error(fmt::format("{}: {} colour channels, only 3 (RGB) are supported", path, channels));
  // Directions: one light list per view, all equal.
  MesoDataset d;
  const std::uint32_t views = r.count("views", 12);
  if (views == 0) throw Error(path + ": views = 0");
  std::vector<float> first_lights;
  for (std::uint32_t v = 0; v < views; ++v) {
    const auto theta = r.read<float>("view theta"), phi = r.read<float>("view phi");
    d.views.push_back(direction_from_degrees(theta * kDegrees, phi * kDegrees));
    const std::uint32_t lights = r.count("lights", 8);
    std::vector<float> list(2 * static_cast<std::size_t>(lights));
    r.bytes(list.data(), list.size() * 4, "light directions");
    if (v == 0)
      first_lights = list;
    else if (list != first_lights)
      throw Error(
          fmt::format("{}: view {} has a different light list from view 0 (all views must share one)", path, v));
  }
  for (std::size_t l = 0; l < first_lights.size() / 2; ++l)
    d.lights.push_back(direction_from_degrees(first_lights[2 * l] * kDegrees, first_lights[2 * l + 1] * kDegrees));
  if (d.lights.empty()) throw Error(path + ": lights = 0");
  d.width = static_cast<int>(r.read<std::uint32_t>("width"));
  d.height = static_cast<int>(r.read<std::uint32_t>("height"));
  if (d.width <= 0 || d.height <= 0) throw Error(fmt::format("{}: width x height is {}x{}", path, d.width, d.height));
  r.skip(static_cast<std::uint64_t>(r.count("rotations", 36)) * 36, "rotations");
  r.read<std::uint32_t>("components");
  const auto model = r.read<std::int32_t>("color_model");
  float mean[3], transform[9];
  r.bytes(mean, sizeof mean, "color_mean");
  r.bytes(transform, sizeof transform, "color_transformation_matrix");
  const std::uint64_t rows = d.lights.size() * d.views.size(), cols = static_cast<std::uint64_t>(d.width) * d.height;
  std::vector<std::vector<float>> u(3), sxv(3);
  std::vector<std::uint32_t> components(3);
  for (int c = 0; c < 3; ++c) {
    const int scalar = r.read<std::uint8_t>("scalar size");
    if (scalar != 2 && scalar != 4)
      throw Error(fmt::format("{}: channel {}: scalar size {}, expected 2 or 4", path, c, scalar));
    components[c] = r.count("channel components", scalar);
    // Without components the texel count would be bounded by nothing in the file.
    if (components[c] == 0) throw Error(fmt::format("{}: channel {}: 0 components, expected at least 1", path, c));
    const auto n_rows = r.read<std::uint32_t>("rows"), n_cols = r.read<std::uint32_t>("cols");
    if (n_rows != rows || n_cols != cols)
      throw Error(
          fmt::format("{}: channel {}: matrix is {}x{}, expected lights*views = {} rows and width*height = {} columns",
                      path, c, n_rows, n_cols, rows, cols));
    read_scalars(r, components[c], scalar, "S");
    u[c] = read_scalars(r, rows * components[c], scalar, "U");
    sxv[c] = read_scalars(r, cols * components[c], scalar, "SxV");
  }
  d.btf.assign(d.views.size() * d.lights.size(), Image(d.width, d.height));
  for (std::size_t v = 0; v < d.views.size(); ++v)
    for (std::size_t l = 0; l < d.lights.size(); ++l) {
      Image& image = d.btf[v * d.lights.size() + l];
      const std::size_t row = l + d.lights.size() * v;
      for (int y = 0; y < d.height; ++y)
        for (int x = 0; x < d.width; ++x) {
          const std::size_t col = static_cast<std::size_t>(x) + static_cast<std::size_t>(d.width) * y;
          float channel[3];
          for (int c = 0; c < 3; ++c) {
            double sum = 0;
            for (std::uint32_t k = 0; k < components[c]; ++k)
              sum += double(u[c][row * components[c] + k]) * sxv[c][col * components[c] + k];
            channel[c] = static_cast<float>(sum);
          }
          const Rgb rgb = to_rgb(channel, model, mean, transform, path);
          image.set(x, y, {rgb.r * scale[0], rgb.g * scale[1], rgb.b * scale[2]});
        }
      check_finite_image(image, fmt::format("{} (view {}, light {})", path, v, l));
    }
  d.units = fmt::format("as stored (DFMF colour model {}, times the RGB scale factor)", model);
  d.cosine_included = cosine;
  d.generation = {{"source", path}, {"importer", "DFMF"}};
  return d;
}

}  // namespace brt
