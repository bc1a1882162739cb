#pragma once
// The .brt asset container (schemas/brt.fbs): identifier "BRT1", a format version, the
// provenance of the file, and one payload. Readers verify the whole buffer before use.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace brt {

constexpr std::uint16_t kAssetFormatMajor = 1;
// 1.1 Material, 1.2 hybrid lighting, 1.3 tile source, 1.4 Transfer, 1.5 what a transfer and a
// lighting depend on (TransferDependencies, LightingSource), 1.6 a transfer's first_order,
// 1.7 its meso_visibility
constexpr std::uint16_t kAssetFormatMinor = 7;

struct Provenance {
  std::string tool_version;
  std::string command_line;
  std::string created_utc;
  std::vector<std::pair<std::string, std::string>> parameters;
};

// Provenance for a file being written now by the command `argv`.
Provenance make_provenance(int argc, const char* const* argv,
                           std::vector<std::pair<std::string, std::string>> parameters);

// What an asset file is, read from its verified buffer: its payload's kind ("SRBF
// lighting", "tensor model", "meso-structure material", "radiance transfer"), format
// version, size and provenance. Throws brt::Error naming the file when it is not a valid
// asset (the typed readers check the payload itself).
struct AssetHeader {
  std::string kind;
  std::uint16_t format_major = 0, format_minor = 0;
  std::size_t bytes = 0;
  Provenance provenance;
};
AssetHeader read_asset_header(const std::string& path);

// A human-readable account of an asset: kind, sizes, errors, provenance.
// Throws brt::Error naming the file when it is not a valid asset.
std::string describe_asset(const std::string& path);

}  // namespace brt
