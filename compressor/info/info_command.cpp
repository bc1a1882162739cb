// brt-compress info FILE: what an asset holds.
#include <fmt/format.h>

#include "compressor/commands.h"
#include "core/asset/asset_file.h"
#include "core/asset/material_asset.h"
#include "core/meso/material_evaluation.h"

namespace brt {
namespace {

// A material's colour, as the transfer sees it (MaterialEvaluator::grey): brt-report's
// plan reads this line to say whether the bounces will need one channel or three.
std::string colour_line(const std::string& path, const std::string& description) {
  if (description.find("kind: meso-structure material") == std::string::npos) return "";
  const MaterialEvaluator evaluator(read_material_asset(path));
  return evaluator.grey() ? "colour: grey (the light weights agree in the three channels)\n"
                          : "colour: rgb\n";
}

}  // namespace

Command add_info_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("info", "print what a .brt asset holds: kind, sizes, errors, provenance");
  auto path = std::make_shared<std::string>();
  app->add_option("FILE", *path, "a .brt asset")->required();
  return {app, [path] {
            const std::string description = describe_asset(*path);
            fmt::print("{}{}", description, colour_line(*path, description));
          }};
}

}  // namespace brt
