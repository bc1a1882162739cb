#include "core/asset/material_asset.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <initializer_list>

#include "core/asset/flatbuffer_access.h"
#include "core/util/error.h"

namespace brt {
namespace {

std::vector<float> flatten(const std::vector<Vec3>& ds) {
  std::vector<float> out;
  for (const Vec3& d : ds)
    out.insert(out.end(), {static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z)});
  return out;
}

std::vector<Vec3> unflatten(const flatbuffers::Vector<float>* v, const std::string& path, const char* field) {
  if (v->size() == 0 || v->size() % 3 != 0)
    throw Error(fmt::format("{}: {} has {} values, expected a positive multiple of 3", path, field, v->size()));
  std::vector<Vec3> out;
  for (flatbuffers::uoffset_t i = 0; i < v->size(); i += 3) {
    out.push_back({v->Get(i), v->Get(i + 1), v->Get(i + 2)});
    if (!(std::fabs(length(out.back()) - 1) < 1e-4))
      throw Error(fmt::format("{}: {}[{}]: expected a unit vector", path, field, i / 3));
  }
  return out;
}

void check_shape(const TensorAsset& t, const std::vector<std::size_t>& expected, const std::string& path,
                 const char* field) {
  if (t.model.shape != expected)
    throw Error(fmt::format("{}: {}.shape is {}, the material's directions and resolution need {}", path, field,
                            shape_text(t.model.shape), shape_text(expected)));
}

flatbuffers::Offset<fb::TileSource> build_tile_source(flatbuffers::FlatBufferBuilder& b, const TileSource& t) {
  std::vector<flatbuffers::Offset<fb::Parameter>> parameters;
  for (const auto& [key, value] : t.parameters)
    parameters.push_back(fb::CreateParameterDirect(b, key.c_str(), fmt::format("{:.17g}", value).c_str()));
  const std::vector<double> tint = {t.reflectance.tint.r, t.reflectance.tint.g, t.reflectance.tint.b};
  return fb::CreateTileSourceDirect(b, static_cast<fb::TileKind>(static_cast<int>(t.kind)), t.name.c_str(), &parameters,
                                    t.voxel, t.path.c_str(), t.grid.c_str(), t.height_scale, t.reflectance.albedo,
                                    &tint, t.reflectance.specular, t.reflectance.roughness, t.shell_bottom, t.shell_top,
                                    t.mesh_crc);
}

TileSource read_tile_source(const fb::TileSource* in, const std::string& path) {
  TileSource t;
  if (!in) return t;
  const int kind = static_cast<int>(in->kind());
  if (kind < 0 || kind > 3) throw Error(fmt::format("{}: tile.kind is {}, expected 0..3", path, kind));
  t.kind = static_cast<TileSource::Kind>(kind);
  t.name = in->name() ? in->name()->str() : "";
  if (in->parameters())
    for (const fb::Parameter* p : *in->parameters()) {
      char* end = nullptr;
      const double value = std::strtod(p->value()->c_str(), &end);
      if (end == p->value()->c_str() || *end != '\0')
        throw Error(
            fmt::format("{}: tile.parameters.{} is '{}', expected a number", path, p->key()->str(), p->value()->str()));
      t.parameters[p->key()->str()] = value;
    }
  t.voxel = in->voxel();
  t.path = in->path() ? in->path()->str() : "";
  t.grid = in->grid() ? in->grid()->str() : "";
  t.height_scale = in->height_scale();
  t.reflectance.albedo = in->albedo();
  if (in->tint() && in->tint()->size() == 3)
    t.reflectance.tint = {in->tint()->Get(0), in->tint()->Get(1), in->tint()->Get(2)};
  t.reflectance.specular = in->specular();
  t.reflectance.roughness = in->roughness();
  t.shell_bottom = in->shell_bottom();
  t.shell_top = in->shell_top();
  t.mesh_crc = in->mesh_crc();
  for (const auto& [value, name] :
       std::initializer_list<std::pair<double, const char*>>{{t.voxel, "voxel"},
                                                             {t.height_scale, "height_scale"},
                                                             {t.reflectance.albedo, "albedo"},
                                                             {t.reflectance.tint.r, "tint"},
                                                             {t.reflectance.tint.g, "tint"},
                                                             {t.reflectance.tint.b, "tint"},
                                                             {t.reflectance.specular, "specular"},
                                                             {t.reflectance.roughness, "roughness"},
                                                             {t.shell_bottom, "shell_bottom"},
                                                             {t.shell_top, "shell_top"}})
    asset_detail::check_stored_number(value, fmt::format("{}: tile.{}", path, name), -1e6, 1e6);
  for (const auto& [key, value] : t.parameters)
    asset_detail::check_stored_number(value, fmt::format("{}: tile.parameters.{}", path, key), -1e6, 1e6);
  return t;
}

}  // namespace

void write_material_asset(const std::string& path, const MaterialAsset& m, const Provenance& provenance) {
  flatbuffers::FlatBufferBuilder builder;
  const auto btf = asset_detail::build_tensor_model(builder, m.btf);
  const auto votf =
      m.votf ? asset_detail::build_tensor_model(builder, *m.votf) : flatbuffers::Offset<fb::TensorModel>();
  const std::vector<float> lights = flatten(m.lights), views = flatten(m.views);
  const std::vector<double> tile = {m.tile_size[0], m.tile_size[1]};
  const auto source = build_tile_source(builder, m.tile);
  const auto payload = fb::CreateMaterialDirect(
      builder, btf, votf, &lights, &views, static_cast<std::uint32_t>(m.width), static_cast<std::uint32_t>(m.height),
      &tile, m.units.c_str(), m.cosine_included,
      m.dataset_had_votf ? fb::VotfAbsence::CompleteCoverage : fb::VotfAbsence::NotInDataset, source);
  asset_detail::finish_and_write(builder, path, provenance, fb::Payload::Material, payload.Union());
}

MaterialAsset read_material_asset(const std::string& path, Provenance* provenance) {
  const std::vector<std::uint8_t> bytes = asset_detail::read_verified(path);
  const fb::Material* in = asset_detail::payload_as<fb::Material>(bytes, path, "a meso-structure material");
  MaterialAsset m;
  m.btf = asset_detail::read_tensor_model(*in->btf(), path, "btf");
  if (in->votf()) m.votf = asset_detail::read_tensor_model(*in->votf(), path, "votf");
  m.dataset_had_votf = in->votf() || in->votf_absence() != fb::VotfAbsence::NotInDataset;
  m.lights = unflatten(in->light_directions(), path, "light_directions");
  m.views = unflatten(in->view_directions(), path, "view_directions");
  m.width = static_cast<int>(in->width());
  m.height = static_cast<int>(in->height());
  if (in->tile_size() && in->tile_size()->size() == 2) {
    m.tile_size[0] = in->tile_size()->Get(0);
    m.tile_size[1] = in->tile_size()->Get(1);
    for (const double t : m.tile_size) asset_detail::check_stored_number(t, path + ": tile_size", 0);
  }
  m.units = in->units() ? in->units()->str() : "";
  m.cosine_included = in->cosine_included();
  m.tile = read_tile_source(in->tile(), path);
  const std::size_t L = m.lights.size(), V = m.views.size(), W = m.width, H = m.height;
  check_shape(m.btf, {L, V, W, H, 3}, path, "btf");
  if (m.votf) check_shape(*m.votf, {V, W, H}, path, "votf");
  if (provenance) *provenance = asset_detail::read_provenance(asset_detail::root(bytes)->provenance());
  return m;
}

namespace asset_detail {

std::string describe_material(const fb::Material& in) {
  std::string out =
      fmt::format("{} lights x {} views, {}x{} texels, values: {}\n", in.light_directions()->size() / 3,
                  in.view_directions()->size() / 3, in.width(), in.height(), in.units() ? in.units()->str() : "");
  out += "BTF:\n" + describe_tensor(*in.btf());
  out += in.votf()                                            ? "VOTF:\n" + describe_tensor(*in.votf())
         : in.votf_absence() == fb::VotfAbsence::NotInDataset ? "VOTF: none (the dataset has no VOTF)\n"
                                                              : "VOTF: none (coverage is complete at every view)\n";
  const fb::TileSource* t = in.tile();
  if (!t || t->kind() == fb::TileKind::Measured) {
    out += "tile geometry: none (measured data)\n";
  } else {
    out += fmt::format("tile geometry: {}{}{}, shell [{:g}, {:g}] tile units, mesh CRC-32 {:08x}\n",
                       fb::EnumNameTileKind(t->kind()), t->name() && t->name()->size() ? " " + t->name()->str() : "",
                       t->path() && t->path()->size() ? " " + t->path()->str() : "", t->shell_bottom(), t->shell_top(),
                       t->mesh_crc());
  }
  return out;
}

}  // namespace asset_detail
}  // namespace brt
