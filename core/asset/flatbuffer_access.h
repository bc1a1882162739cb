#pragma once
// Internal to core/asset: the generated FlatBuffers types and the shared steps of reading
// and writing them. Only asset .cpp files include this (it pulls in flatbuffers.h).
#include <cstdint>
#include <string>
#include <vector>

#include "brt_generated.h"
#include "core/asset/asset_file.h"
#include "core/asset/tensor_asset.h"
#include "core/util/error.h"

namespace brt::asset_detail {

// Reads `path` and checks size, identifier, structure (the FlatBuffers verifier) and
// format version; throws brt::Error naming the file and what was wrong.
std::vector<std::uint8_t> read_verified(const std::string& path);

// The root of bytes returned by read_verified.
const fb::Asset* root(const std::vector<std::uint8_t>& bytes);

// The payload of the expected kind, or brt::Error naming what the file holds instead.
std::string payload_kind(fb::Payload type);
template <typename T>
const T* payload_as(const std::vector<std::uint8_t>& bytes, const std::string& path, const char* expected_kind) {
  const fb::Asset* asset = root(bytes);
  const T* payload = asset->payload_as<T>();
  if (payload == nullptr)
    throw Error(path + ": holds " + payload_kind(asset->payload_type()) + ", expected " + expected_kind);
  return payload;
}

flatbuffers::Offset<fb::Provenance> build_provenance(flatbuffers::FlatBufferBuilder& builder,
                                                     const Provenance& provenance);
Provenance read_provenance(const fb::Provenance* provenance);

// Stored values beyond this magnitude are refused as corrupt: no lighting weight, BTF,
// VOTF or transfer value comes near it, and the product of two stays finite in float.
constexpr double kMaxStoredMagnitude = 1e18;

// Throws brt::Error naming `where`[index] unless every value is finite and within
// +-kMaxStoredMagnitude (a checksum only says the bytes are the ones written: a writer's
// bug or an edited file with a recomputed checksum must still not reach a renderer).
void check_stored_values(const float* values, std::size_t count, const std::string& where);
// The same for one number, which must also lie in [lo, hi].
void check_stored_number(double value, const std::string& where, double lo = -kMaxStoredMagnitude,
                         double hi = kMaxStoredMagnitude);

// Finishes the Asset table with the identifier and writes it atomically.
void finish_and_write(flatbuffers::FlatBufferBuilder& builder, const std::string& path, const Provenance& provenance,
                      fb::Payload type, flatbuffers::Offset<void> payload);

// Per-payload descriptions for `brt-compress info`.
std::string describe_lighting(const fb::SrbfLighting& lighting);
std::string describe_tensor(const fb::TensorModel& tensor);
std::string describe_material(const fb::Material& material);
std::string describe_transfer(const fb::Transfer& transfer);

// A tensor model table, alone or inside a material; `field` names it in messages.
flatbuffers::Offset<fb::TensorModel> build_tensor_model(flatbuffers::FlatBufferBuilder& builder,
                                                        const TensorAsset& asset);
TensorAsset read_tensor_model(const fb::TensorModel& model, const std::string& path, const std::string& field);

}  // namespace brt::asset_detail
