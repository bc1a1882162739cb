// brt-compress info FILE [--json]: what an asset holds.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "compressor/commands.h"
#include "compressor/facts/output_facts.h"
#include "core/asset/asset_file.h"
#include "core/asset/material_asset.h"
#include "core/meso/material_evaluation.h"

namespace brt {
namespace {

// A material's colour, as the transfer sees it (MaterialEvaluator::grey): whether the
// bounces of a scene with it need one channel or three.
std::string colour_line(const std::string& path, const std::string& description) {
  if (description.find("kind: meso-structure material") == std::string::npos) return "";
  const MaterialEvaluator evaluator(read_material_asset(path));
  return evaluator.grey() ? "colour: grey (the light weights agree in the three channels)\n" : "colour: rgb\n";
}

}  // namespace

Command add_info_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("info", "print what a .brt asset holds: kind, sizes, errors, provenance");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  app->add_option("FILE", *path, "a .brt asset")->required();
  app->add_flag("--json", *json, "the same as one JSON object (what brt-report reads)");
  return {app, [path, json] {
            if (*json) {
              fmt::print("{}\n", asset_facts(*path).dump(1));
              return;
            }
            const std::string description = describe_asset(*path);
            fmt::print("{}{}", description, colour_line(*path, description));
          }};
}

}  // namespace brt
