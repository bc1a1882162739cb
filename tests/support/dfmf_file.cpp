#include "tests/support/dfmf_file.h"

#include <cmath>
#include <cstdint>

namespace brt::test {
namespace {

class DfmfWriter {
 public:
  template <typename T>
  void put(T v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  std::string bytes = "!DFMF08FCR";
};

}  // namespace

std::string dfmf_file(int scalar_size, std::vector<std::vector<float>>& u, std::vector<std::vector<float>>& sxv) {
  DfmfWriter w;
  // Meta, version 3: size, version, 3 x 80 chars, ppmm, scale[3], cosine flag, xml.
  const std::uint32_t meta_size = 4 + 4 + 240 + 4 + 12 + 4 + 4 + 5;
  w.put(meta_size);
  w.put(std::uint32_t{3});
  w.bytes.append(240, '\0');
  w.put(1.0f);
  for (int c = 0; c < 3; ++c) w.put(1.0f);
  w.put(std::uint32_t{1});
  w.put(std::uint32_t{5});
  w.bytes += "<x/>\n";
  const float lights[3][2] = {{0, 0}, {0.5f, 1}, {1, 4}};
  w.put(std::uint32_t{2});  // views
  for (int v = 0; v < 2; ++v) {
    w.put(0.25f * v);
    w.put(1.5f * v);
    w.put(std::uint32_t{3});
    for (const auto& l : lights) {
      w.put(l[0]);
      w.put(l[1]);
    }
  }
  w.put(std::uint32_t{kDfmfWidth});
  w.put(std::uint32_t{kDfmfHeight});
  w.put(std::uint32_t{0});  // rotations
  w.put(std::uint32_t{2});  // components
  w.put(std::int32_t{0});   // RGB
  for (int i = 0; i < 12; ++i) w.put(0.0f);
  const std::uint32_t rows = 6, cols = kDfmfWidth * kDfmfHeight, k = 2;
  u.assign(3, {});
  sxv.assign(3, {});
  for (int c = 0; c < 3; ++c) {
    w.put(static_cast<std::uint8_t>(scalar_size));
    w.put(k);
    w.put(rows);
    w.put(cols);
    auto put_value = [&](float v) {
      if (scalar_size == 4) {
        w.put(v);
      } else {  // values k/8 in [0, 2): exactly representable as halves
        const int e = v == 0 ? 0 : static_cast<int>(std::floor(std::log2(v)));
        const auto mantissa = static_cast<std::uint16_t>(std::lround((v / std::ldexp(1.0, e) - 1) * 1024));
        w.put(v == 0 ? std::uint16_t{0} : static_cast<std::uint16_t>(((e + 15) << 10) | mantissa));
      }
    };
    for (std::uint32_t i = 0; i < k; ++i) put_value(1.0f);  // S (already folded into SxV)
    for (std::uint32_t i = 0; i < rows * k; ++i) u[c].push_back(static_cast<float>((i * 3 + c) % 13 + 1) / 8);
    for (float v : u[c]) put_value(v);
    for (std::uint32_t i = 0; i < cols * k; ++i) sxv[c].push_back(static_cast<float>((i * 5 + c) % 11 + 1) / 8);
    for (float v : sxv[c]) put_value(v);
  }
  return w.bytes;
}

}  // namespace brt::test
