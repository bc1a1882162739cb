#include "core/asset/asset_file.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "core/asset/flatbuffer_access.h"
#include "core/asset/lighting_asset.h"
#include "core/asset/material_asset.h"
#include "core/asset/tensor_asset.h"
#include "core/asset/transfer_asset.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace brt {

Provenance make_provenance(int argc, const char* const* argv,
                           std::vector<std::pair<std::string, std::string>> parameters) {
  Provenance p;
  p.tool_version = std::string("brt ") + BRT_VERSION;
  for (int i = 0; i < argc; ++i) p.command_line += (i ? " " : "") + std::string(argv[i]);
  // No creation time: the same inputs and settings give the same bytes (cmp of two runs
  // succeeds); when a file was made is the file system's to say, timings are in the reports.
  p.parameters = std::move(parameters);
  return p;
}

namespace {

// Since format 1.2 every asset ends with "BRTC" and the CRC-32 (zlib's, little-endian) of
// all bytes before it: a flipped byte anywhere is found before the data is used.
constexpr char kTrailerMagic[4] = {'B', 'R', 'T', 'C'};

std::uint32_t crc32_of(const std::uint8_t* data, std::size_t size) {
  uLong crc = crc32(0L, Z_NULL, 0);
  for (std::size_t done = 0; done < size;) {  // zlib takes 32-bit lengths
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(size - done, 1u << 30));
    crc = crc32(crc, data + done, chunk);
    done += chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

// Bytes as text for a message: printable ASCII as is, everything else as \xNN (a PNG's
// \r\n\032 must not reach the terminal, an EXR's \0 must not cut the message).
std::string printable(const std::uint8_t* bytes, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i)
    out += bytes[i] >= 32 && bytes[i] < 127 && bytes[i] != '\\' ? std::string(1, char(bytes[i]))
                                                                : fmt::format("\\x{:02x}", bytes[i]);
  return out;
}

// Vectors of 8-byte values (lobes, tensor shapes, tile sizes) must be 8-byte aligned in
// the buffer, as the builder writes them: reading a misaligned double is undefined
// behaviour, and the FlatBuffers verifier checks only the 4-byte length in front.
template <typename V>
void check_aligned(const V* vector, const std::string& path, const char* field) {
  if (vector && reinterpret_cast<std::uintptr_t>(vector->Data()) % 8 != 0)
    throw Error(path + ": " + field + ": misaligned data: the file is damaged");
}

void check_alignment(const fb::Asset* asset, const std::string& path) {
  if (const fb::SrbfLighting* l = asset->payload_as_SrbfLighting()) check_aligned(l->lobes(), path, "lobes");
  if (const fb::TensorModel* t = asset->payload_as_TensorModel()) check_aligned(t->shape(), path, "shape");
  if (const fb::Material* m = asset->payload_as_Material()) {
    check_aligned(m->btf()->shape(), path, "btf.shape");
    if (m->votf()) check_aligned(m->votf()->shape(), path, "votf.shape");
    check_aligned(m->tile_size(), path, "tile_size");
  }
  if (const fb::Transfer* t = asset->payload_as_Transfer())
    for (flatbuffers::uoffset_t i = 0; i < t->objects()->size(); ++i)
      check_aligned(t->objects()->Get(i)->model()->shape(), path, fmt::format("objects[{}].model.shape", i).c_str());
}

}  // namespace

namespace asset_detail {

std::vector<std::uint8_t> read_verified(const std::string& path) {
  std::vector<std::uint8_t> bytes = read_whole_file(path);
  if (bytes.size() < 8)
    throw Error(fmt::format("{}: not a brt asset: {} bytes, too short for a header", path, bytes.size()));
  if (!fb::AssetBufferHasIdentifier(bytes.data()))
    throw Error(fmt::format("{}: not a brt asset: file identifier is '{}', expected '{}'", path,
                            printable(bytes.data() + 4, 4), fb::AssetIdentifier()));
  const bool has_trailer = bytes.size() >= 16 && std::memcmp(&bytes[bytes.size() - 8], kTrailerMagic, 4) == 0;
  if (has_trailer) {
    std::uint32_t stored = 0;
    for (int i = 0; i < 4; ++i) stored |= std::uint32_t(bytes[bytes.size() - 4 + i]) << (8 * i);
    const std::uint32_t computed = crc32_of(bytes.data(), bytes.size() - 8);
    if (stored != computed)
      throw Error(fmt::format("{}: checksum mismatch (stored {:08x}, computed {:08x}): the file is damaged", path,
                              stored, computed));
    bytes.resize(bytes.size() - 8);
  }
  flatbuffers::Verifier verifier(bytes.data(), bytes.size());
  if (!fb::VerifyAssetBuffer(verifier))
    throw Error(path + ": corrupt or truncated brt asset: FlatBuffers verification failed");
  const fb::Asset* asset = fb::GetAsset(bytes.data());
  if (asset->format_major() > kAssetFormatMajor)
    throw Error(fmt::format("{}: asset format {}.{} is newer than this brt reads ({}.{}); upgrade brt", path,
                            asset->format_major(), asset->format_minor(), kAssetFormatMajor, kAssetFormatMinor));
  if (asset->format_major() == 0) throw Error(path + ": asset format_major is 0, expected 1 or later");
  if (!has_trailer && (asset->format_major() > 1 || asset->format_minor() >= 2))
    throw Error(path + ": no checksum trailer (format 1.2 and later have one): the file is truncated or damaged");
  check_alignment(asset, path);
  return bytes;
}

const fb::Asset* root(const std::vector<std::uint8_t>& bytes) { return fb::GetAsset(bytes.data()); }

void check_stored_values(const float* values, std::size_t count, const std::string& where) {
  for (std::size_t i = 0; i < count; ++i)
    if (!(std::fabs(values[i]) <= kMaxStoredMagnitude))
      throw Error(fmt::format("{}[{}]: {:g} is not a finite value within +-{:g} (a corrupt or hand-made file)", where,
                              i, values[i], kMaxStoredMagnitude));
}

void check_stored_number(double value, const std::string& where, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    throw Error(fmt::format("{}: {:g} is outside [{:g}, {:g}] (a corrupt or hand-made file)", where, value, lo, hi));
}

std::string payload_kind(fb::Payload type) {
  switch (type) {
    case fb::Payload::SrbfLighting:
      return "SRBF lighting";
    case fb::Payload::TensorModel:
      return "tensor model";
    case fb::Payload::Material:
      return "meso-structure material";
    case fb::Payload::Transfer:
      return "radiance transfer";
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
  std::vector<std::uint8_t> bytes(data, data + builder.GetSize());
  const std::uint32_t crc = crc32_of(bytes.data(), bytes.size());
  bytes.insert(bytes.end(), kTrailerMagic, kTrailerMagic + 4);
  for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<std::uint8_t>(crc >> (8 * i)));
  write_file_atomically(path, bytes);
}

}  // namespace asset_detail

AssetHeader read_asset_header(const std::string& path) {
  using namespace asset_detail;
  const std::vector<std::uint8_t> bytes = read_verified(path);
  const fb::Asset* asset = root(bytes);
  return {payload_kind(asset->payload_type()), asset->format_major(), asset->format_minor(), bytes.size(),
          read_provenance(asset->provenance())};
}

std::string describe_asset(const std::string& path) {
  using namespace asset_detail;
  const std::vector<std::uint8_t> bytes = read_verified(path);
  const fb::Asset* asset = root(bytes);
  std::string out = fmt::format("{}: brt asset, format {}.{}, {} bytes\n", path, asset->format_major(),
                                asset->format_minor(), bytes.size());
  out += "kind: " + payload_kind(asset->payload_type()) + "\n";
  // The reader a renderer uses first: info shows only what it would accept (every field
  // checked against the others, every value finite).
  switch (asset->payload_type()) {
    case fb::Payload::SrbfLighting:
      read_lighting_asset(path);
      break;
    case fb::Payload::TensorModel:
      read_tensor_asset(path);
      break;
    case fb::Payload::Material:
      read_material_asset(path);
      break;
    case fb::Payload::Transfer:
      read_transfer_asset(path);
      break;
    default:
      break;
  }
  if (asset->payload_type() == fb::Payload::SrbfLighting) out += describe_lighting(*asset->payload_as_SrbfLighting());
  if (asset->payload_type() == fb::Payload::TensorModel) out += describe_tensor(*asset->payload_as_TensorModel());
  if (asset->payload_type() == fb::Payload::Material) out += describe_material(*asset->payload_as_Material());
  if (asset->payload_type() == fb::Payload::Transfer) out += describe_transfer(*asset->payload_as_Transfer());
  const Provenance p = read_provenance(asset->provenance());
  out += fmt::format("provenance:\n  tool: {}\n  created: {}\n  command: {}\n", p.tool_version,
                     p.created_utc.empty() ? "not recorded (assets are reproducible)" : p.created_utc, p.command_line);
  if (!p.parameters.empty()) out += "  parameters:\n";
  for (const auto& [key, value] : p.parameters) out += fmt::format("    {} = {}\n", key, value);
  return out;
}

}  // namespace brt
