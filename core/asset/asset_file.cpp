#include "core/asset/asset_file.h"

#include <ctime>

#include <fmt/format.h>

#include "core/asset/atomic_file.h"
#include "core/asset/flatbuffer_access.h"
#include "core/util/error.h"

namespace brt {

Provenance make_provenance(int argc, const char* const* argv,
                           std::vector<std::pair<std::string, std::string>> parameters) {
  Provenance p;
  p.tool_version = std::string("brt ") + BRT_VERSION;
  for (int i = 0; i < argc; ++i) p.command_line += (i ? " " : "") + std::string(argv[i]);
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &utc);
  p.created_utc = stamp;
  p.parameters = std::move(parameters);
  return p;
}

namespace asset_detail {

std::vector<std::uint8_t> read_verified(const std::string& path) {
  std::vector<std::uint8_t> bytes = read_whole_file(path);
  if (bytes.size() < 8)
    throw Error(fmt::format("{}: not a brt asset: {} bytes, too short for a header", path, bytes.size()));
  if (!fb::AssetBufferHasIdentifier(bytes.data()))
    throw Error(fmt::format("{}: not a brt asset: file identifier is '{}', expected '{}'", path,
                            std::string(reinterpret_cast<const char*>(bytes.data()) + 4, 4), fb::AssetIdentifier()));
  flatbuffers::Verifier verifier(bytes.data(), bytes.size());
  if (!fb::VerifyAssetBuffer(verifier))
    throw Error(path + ": corrupt or truncated brt asset: FlatBuffers verification failed");
  const fb::Asset* asset = fb::GetAsset(bytes.data());
  if (asset->format_major() > kAssetFormatMajor)
    throw Error(fmt::format("{}: asset format {}.{} is newer than this brt reads ({}.{}); upgrade brt", path,
                            asset->format_major(), asset->format_minor(), kAssetFormatMajor, kAssetFormatMinor));
  if (asset->format_major() == 0) throw Error(path + ": asset format_major is 0, expected 1 or later");
  return bytes;
}

const fb::Asset* root(const std::vector<std::uint8_t>& bytes) { return fb::GetAsset(bytes.data()); }

std::string payload_kind(fb::Payload type) {
  switch (type) {
    case fb::Payload::SrbfLighting:
      return "SRBF lighting";
    case fb::Payload::TensorModel:
      return "tensor model";
    case fb::Payload::Material:
      return "meso-structure material";
    default:
      return fmt::format("an unknown payload (type {})", static_cast<int>(type));
  }
}

flatbuffers::Offset<fb::Provenance> build_provenance(flatbuffers::FlatBufferBuilder& builder,
                                                     const Provenance& provenance) {
  std::vector<flatbuffers::Offset<fb::Parameter>> parameters;
  for (const auto& [key, value] : provenance.parameters)
    parameters.push_back(fb::CreateParameterDirect(builder, key.c_str(), value.c_str()));
  return fb::CreateProvenanceDirect(builder, provenance.tool_version.c_str(), provenance.command_line.c_str(),
                                    provenance.created_utc.c_str(), &parameters);
}

Provenance read_provenance(const fb::Provenance* provenance) {
  Provenance p;
  auto text = [](const flatbuffers::String* s) { return s ? s->str() : std::string(); };
  p.tool_version = text(provenance->tool_version());
  p.command_line = text(provenance->command_line());
  p.created_utc = text(provenance->created_utc());
  if (provenance->parameters())
    for (const fb::Parameter* parameter : *provenance->parameters())
      p.parameters.emplace_back(parameter->key()->str(), parameter->value()->str());
  return p;
}

void finish_and_write(flatbuffers::FlatBufferBuilder& builder, const std::string& path, const Provenance& provenance,
                      fb::Payload type, flatbuffers::Offset<void> payload) {
  const auto provenance_offset = build_provenance(builder, provenance);
  const auto asset = fb::CreateAsset(builder, kAssetFormatMajor, kAssetFormatMinor, provenance_offset, type, payload);
  fb::FinishAssetBuffer(builder, asset);
  const std::uint8_t* data = builder.GetBufferPointer();
  write_file_atomically(path, std::vector<std::uint8_t>(data, data + builder.GetSize()));
}

}  // namespace asset_detail

std::string describe_asset(const std::string& path) {
  using namespace asset_detail;
  const std::vector<std::uint8_t> bytes = read_verified(path);
  const fb::Asset* asset = root(bytes);
  std::string out = fmt::format("{}: brt asset, format {}.{}, {} bytes\n", path, asset->format_major(),
                                asset->format_minor(), bytes.size());
  out += "kind: " + payload_kind(asset->payload_type()) + "\n";
  if (asset->payload_type() == fb::Payload::SrbfLighting) out += describe_lighting(*asset->payload_as_SrbfLighting());
  if (asset->payload_type() == fb::Payload::TensorModel) out += describe_tensor(*asset->payload_as_TensorModel());
  if (asset->payload_type() == fb::Payload::Material) out += describe_material(*asset->payload_as_Material());
  const Provenance p = read_provenance(asset->provenance());
  out += fmt::format("provenance:\n  tool: {}\n  created: {}\n  command: {}\n", p.tool_version, p.created_utc,
                     p.command_line);
  if (!p.parameters.empty()) out += "  parameters:\n";
  for (const auto& [key, value] : p.parameters) out += fmt::format("    {} = {}\n", key, value);
  return out;
}

}  // namespace brt
