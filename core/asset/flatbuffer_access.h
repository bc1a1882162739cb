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
