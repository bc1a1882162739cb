#include "core/asset/transfer_asset.h"

#include <fmt/format.h>

#include "core/asset/flatbuffer_access.h"
#include "core/sphere/icosphere.h"
#include "core/util/error.h"

namespace brt {

void write_transfer_asset(const std::string& path, const TransferAsset& t, const Provenance& provenance) {
  flatbuffers::FlatBufferBuilder builder;
  std::vector<flatbuffers::Offset<fb::TransferObject>> objects;
  for (const TransferObjectAsset& o : t.objects) {
    const auto model = asset_detail::build_tensor_model(builder, o.model);
    const auto depends = o.has_dependencies
                             ? fb::CreateTransferDependenciesDirect(builder, o.uv_crc, o.normal_crc, &o.albedo)
                             : flatbuffers::Offset<fb::TransferDependencies>();
    objects.push_back(fb::CreateTransferObjectDirect(
        builder, o.name.c_str(), o.vertex_count, o.mesh_crc, o.tile_size, o.material.c_str(), o.material_crc,
        &o.light_basis_offsets, o.light_basis_size, model, o.projection_error, o.compression_error, depends));
  }
  const auto payload = fb::CreateTransferDirect(builder, t.srbf_level, t.srbf_bandwidth, t.directions,
                                                t.bounce_directions, t.bounces, &objects, t.first_order,
                                                t.meso_visibility);
  asset_detail::finish_and_write(builder, path, provenance, fb::Payload::Transfer, payload.Union());
}

TransferAsset read_transfer_asset(const std::string& path, Provenance* provenance) {
  const std::vector<std::uint8_t> bytes = asset_detail::read_verified(path);
  const fb::Transfer* in = asset_detail::payload_as<fb::Transfer>(bytes, path, "a radiance transfer");
  TransferAsset t;
  t.srbf_level = in->srbf_level();
  t.srbf_bandwidth = in->srbf_bandwidth();
  t.directions = in->directions();
  t.bounce_directions = in->bounce_directions();
  t.bounces = in->bounces();
  t.first_order = in->first_order();
  t.meso_visibility = in->meso_visibility();
  if (t.first_order < 0 || t.first_order > std::max(0, std::min(1, t.bounces)))
    throw Error(fmt::format("{}: first_order is {} with {} bounces, expected 0, or 1 with at least one bounce", path,
                            t.first_order, t.bounces));
  if (t.srbf_level < 0 || t.srbf_level > 5)
    throw Error(fmt::format("{}: srbf_level is {}, expected 0..5", path, t.srbf_level));
  asset_detail::check_stored_number(t.srbf_bandwidth, path + ": srbf_bandwidth", 1e-6, 1e6);
  const std::size_t lobes = static_cast<std::size_t>(icosphere_size(t.srbf_level));
  for (flatbuffers::uoffset_t i = 0; i < in->objects()->size(); ++i) {
    const fb::TransferObject* o = in->objects()->Get(i);
    const std::string field = fmt::format("objects[{}]", i);
    TransferObjectAsset a;
    a.name = o->name() ? o->name()->str() : "";
    a.vertex_count = o->vertex_count();
    a.mesh_crc = o->mesh_crc();
    a.tile_size = o->tile_size();
    a.material = o->material() ? o->material()->str() : "";
    a.material_crc = o->material_crc();
    if (o->light_basis_offsets())
      a.light_basis_offsets.assign(o->light_basis_offsets()->begin(), o->light_basis_offsets()->end());
    a.light_basis_size = o->light_basis_size();
    a.model = asset_detail::read_tensor_model(*o->model(), path, field + ".model");
    a.projection_error = o->projection_error();
    a.compression_error = o->compression_error();
    if (const fb::TransferDependencies* d = o->depends()) {
      a.has_dependencies = true;
      a.uv_crc = d->uv_crc();
      a.normal_crc = d->normal_crc();
      if (d->albedo()) a.albedo.assign(d->albedo()->begin(), d->albedo()->end());
      for (const double v : a.albedo)
        asset_detail::check_stored_number(v, path + ": " + field + ".depends.albedo", 0, 1);
    }
    asset_detail::check_stored_number(a.tile_size, path + ": " + field + ".tile_size", 0);
    asset_detail::check_stored_number(a.projection_error, path + ": " + field + ".projection_error", 0);
    asset_detail::check_stored_number(a.compression_error, path + ": " + field + ".compression_error", 0);
    const std::vector<std::size_t> expected = {3 * std::size_t(a.light_basis_size), lobes, a.vertex_count};
    if (a.model.model.shape != expected)
      throw Error(fmt::format("{}: {}.model.shape is {}, expected {} (3 x light basis, lobes, vertices)", path, field,
                              shape_text(a.model.model.shape), shape_text(expected)));
    t.objects.push_back(std::move(a));
  }
  if (provenance) *provenance = asset_detail::read_provenance(asset_detail::root(bytes)->provenance());
  return t;
}

namespace asset_detail {

std::string describe_transfer(const fb::Transfer& in) {
  std::string out = fmt::format(
      "SRBF set: icosphere level {} ({} lobes, lambda {:.4g}); {} direct directions, {} "
      "bounce directions, {} bounces{}{}\n",
      in.srbf_level(), icosphere_size(std::max(0, std::min(5, in.srbf_level()))), in.srbf_bandwidth(), in.directions(),
      in.bounce_directions(), in.bounces(), in.first_order() == 1 ? " (the bounces only, no direct light)" : "",
      in.meso_visibility() ? "" : "; no light through the materials' holes (--no-meso-visibility)");
  for (const fb::TransferObject* o : *in.objects())
    out += fmt::format(
        "object '{}': {} vertices (mesh CRC-32 {:08x}), material {} (CRC-32 {:08x}), tile size {:g}, "
        "light basis {}, projection error {:.4g}, compression error {:.4g}\n{}",
        o->name() ? o->name()->str() : "", o->vertex_count(), o->mesh_crc(), o->material() ? o->material()->str() : "",
        o->material_crc(), o->tile_size(), o->light_basis_size(), o->projection_error(), o->compression_error(),
        describe_tensor(*o->model()));
  return out;
}

}  // namespace asset_detail
}  // namespace brt
