#pragma once
// Facts as data: what brt-compress knows of the files it writes and reads, as JSON, for
// whoever plans work on them (brt-report reads these and parses no printed line).
//  - asset_facts: what an asset holds (`brt-compress info --json`);
//  - a sidecar OUTPUT.json beside each output of light, material, transfer and mesh: what
//    the command measured (errors, sizes, clusters, ranks, times), written with the output.
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace brt {

struct TensorAsset;
class OutputGroup;

// Throws brt::Error naming the file when it is not a valid asset.
nlohmann::json asset_facts(const std::string& path);
nlohmann::json tensor_facts(const TensorAsset& tensor);

// OUTPUT + ".json": beside the output, never clashing with a scene or config of the same stem.
std::string sidecar_path(const std::string& output);
// `facts` written to the group's temporary for `sidecar_path(output)` (committed with the output).
void write_sidecar(OutputGroup& files, const std::string& output, const nlohmann::json& facts);

}  // namespace brt
