#include "core/asset/lighting_asset.h"

#include <cmath>

#include <fmt/format.h>

#include "core/asset/flatbuffer_access.h"
#include "core/srbf/gaussian.h"
#include "core/util/error.h"

namespace brt {
namespace {

void check_lobe(const Lobe& lobe, std::size_t index, const std::string& path) {
  const auto field = [&](const char* name) { return fmt::format("{}: lobes[{}].{}", path, index, name); };
  if (!(std::abs(length(lobe.centre) - 1.0) < 1e-6)) throw Error(field("centre") + ": expected a unit vector");
  if (!(lobe.bandwidth > 0 && lobe.bandwidth <= kMaxBandwidth))
    throw Error(field("bandwidth") + fmt::format(": {} is outside (0, {:g}]", lobe.bandwidth, kMaxBandwidth));
  for (const double w : {lobe.weight.r, lobe.weight.g, lobe.weight.b})
    asset_detail::check_stored_number(w, field("weight"));
}

}  // namespace

void write_lighting_asset(const std::string& path, const LightingAsset& lighting, const Provenance& provenance) {
  flatbuffers::FlatBufferBuilder builder;
  std::vector<fb::Lobe> lobes;
  lobes.reserve(lighting.lobes.size());
  for (const Lobe& l : lighting.lobes)
    lobes.emplace_back(l.centre.x, l.centre.y, l.centre.z, l.bandwidth, l.weight.r, l.weight.g, l.weight.b);
  const fb::LobeBasis basis = lighting.basis == LobeBasis::Uniform ? fb::LobeBasis::Uniform
                              : lighting.basis == LobeBasis::Free  ? fb::LobeBasis::Free
                                                                   : fb::LobeBasis::Hybrid;
  const LightingErrors& e = lighting.errors;
  const LightingErrors& sh = lighting.sh_errors;
  const auto source = lighting.has_source()
                          ? fb::CreateLightingSourceDirect(builder, lighting.source_path.c_str(), lighting.source_crc)
                          : flatbuffers::Offset<fb::LightingSource>();
  const auto payload = fb::CreateSrbfLightingDirect(
      builder, basis, lighting.icosphere_level, &lobes, lighting.source_width, lighting.source_height, e.relative_l2,
      lighting.uniform_relative_l2_error, lighting.sh_order, sh.relative_l2, lighting.negative_pixels_clamped,
      lighting.free_lobes, e.energy_ratio, e.irradiance, e.glossy, sh.energy_ratio, sh.irradiance, sh.glossy, source);
  asset_detail::finish_and_write(builder, path, provenance, fb::Payload::SrbfLighting, payload.Union());
}

LightingAsset read_lighting_asset(const std::string& path, Provenance* provenance) {
  const std::vector<std::uint8_t> bytes = asset_detail::read_verified(path);
  const fb::SrbfLighting* in = asset_detail::payload_as<fb::SrbfLighting>(bytes, path, "SRBF lighting");
  LightingAsset out;
  out.basis = in->basis() == fb::LobeBasis::Free     ? LobeBasis::Free
              : in->basis() == fb::LobeBasis::Hybrid ? LobeBasis::Hybrid
                                                     : LobeBasis::Uniform;
  out.icosphere_level = in->icosphere_level();
  out.free_lobes = in->free_lobes();
  if (out.free_lobes < 0 || out.free_lobes > static_cast<int>(in->lobes()->size()))
    throw Error(
        fmt::format("{}: free_lobes: {} is outside 0..{} (the lobe count)", path, out.free_lobes, in->lobes()->size()));
  for (const fb::Lobe* l : *in->lobes()) {
    out.lobes.push_back(
        {{l->centre_x(), l->centre_y(), l->centre_z()}, l->bandwidth(), {l->weight_r(), l->weight_g(), l->weight_b()}});
    check_lobe(out.lobes.back(), out.lobes.size() - 1, path);
  }
  out.source_width = in->source_width();
  out.source_height = in->source_height();
  out.errors = {in->relative_l2_error(), in->energy_ratio(), in->irradiance_error(), in->glossy_error()};
  out.uniform_relative_l2_error = in->uniform_relative_l2_error();
  out.sh_order = in->sh_order();
  out.sh_errors = {in->sh_relative_l2_error(), in->sh_energy_ratio(), in->sh_irradiance_error(), in->sh_glossy_error()};
  out.negative_pixels_clamped = in->negative_pixels_clamped();
  if (in->source() && in->source()->path()) {
    out.source_path = in->source()->path()->str();
    out.source_crc = in->source()->content_crc();
  }
  if (provenance) *provenance = asset_detail::read_provenance(asset_detail::root(bytes)->provenance());
  return out;
}

namespace asset_detail {

std::string describe_lighting(const fb::SrbfLighting& lighting) {
  double min_bandwidth = INFINITY, max_bandwidth = 0;
  for (const fb::Lobe* l : *lighting.lobes()) {
    min_bandwidth = std::min(min_bandwidth, l->bandwidth());
    max_bandwidth = std::max(max_bandwidth, l->bandwidth());
  }
  const std::string basis =
      lighting.basis() == fb::LobeBasis::Free
          ? fmt::format("free, refined from icosphere level {}", lighting.icosphere_level())
      : lighting.basis() == fb::LobeBasis::Hybrid
          ? fmt::format("icosphere level {} + {} free lobes", lighting.icosphere_level(), lighting.free_lobes())
          : fmt::format("uniform, icosphere level {}", lighting.icosphere_level());
  std::string out = fmt::format("lobes: {} ({}), bandwidth {:.4g} .. {:.4g}\n", lighting.lobes()->size(), basis,
                                lighting.lobes()->size() ? min_bandwidth : 0.0, max_bandwidth);
  out += fmt::format("fitted to: {} x {} lat-long map ({} negative values clamped)", lighting.source_width(),
                     lighting.source_height(), lighting.negative_pixels_clamped());
  if (lighting.source() && lighting.source()->path())
    out += fmt::format(", {} (CRC-32 {:08x})", lighting.source()->path()->str(), lighting.source()->content_crc());
  out += "\n";
  out += fmt::format("relative L2 error: {:.6g}, energy ratio {:.6g}, irradiance error {:.6g}, glossy error {:.6g}\n",
                     lighting.relative_l2_error(), lighting.energy_ratio(), lighting.irradiance_error(),
                     lighting.glossy_error());
  if (lighting.basis() != fb::LobeBasis::Uniform)
    out += fmt::format("uniform fit relative L2 error: {:.6g}\n", lighting.uniform_relative_l2_error());
  out += fmt::format(
      "spherical harmonics order {} ({} coefficients): relative L2 error {:.6g}, energy ratio {:.6g}, "
      "irradiance error {:.6g}, glossy error {:.6g}\n",
      lighting.sh_order(), (lighting.sh_order() + 1) * (lighting.sh_order() + 1), lighting.sh_relative_l2_error(),
      lighting.sh_energy_ratio(), lighting.sh_irradiance_error(), lighting.sh_glossy_error());
  return out;
}

}  // namespace asset_detail
}  // namespace brt
