// brt-compress info FILE: what an asset holds.
#include <fmt/format.h>

#include "compressor/commands.h"
#include "core/asset/asset_file.h"

namespace brt {

Command add_info_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("info", "print what a .brt asset holds: kind, sizes, errors, provenance");
  auto path = std::make_shared<std::string>();
  app->add_option("FILE", *path, "a .brt asset")->required();
  return {app, [path] { fmt::print("{}", describe_asset(*path)); }};
}

}  // namespace brt
