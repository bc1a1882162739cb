// brt-compress import: measured BTF data (image sets, DFMF files) into a dataset folder.
#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>

#include "compressor/commands.h"
#include "compressor/dataset/importers.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/finite_options.h"

namespace brt {

Command add_import_command(CLI::App& parent) {
  CLI::App* app =
      parent.add_subcommand("import", "import a measured BTF (UTIA/Bonn image set folder or UBO2014 .btf DFMF file)");
  struct Args {
    std::string source, output;
    std::vector<double> tile_size;
  };
  auto a = std::make_shared<Args>();
  app->add_option("SRC", a->source, "image-set folder, or .btf file (DFMF)")->required();
  app->add_option("-o,--output", a->output, "dataset folder to create")->required();
  app->add_option("--tile-size", a->tile_size, "tile size in world units along x and z (default 1 1)")
      ->expected(2)
      ->check(kPositive);
  return {app, [a] {
            check_dataset_destination(a->output);
            check_output_paths({a->source}, {a->output});
            if (!std::filesystem::exists(a->source)) throw Error(a->source + ": no such file or folder");
            MesoDataset d =
                std::filesystem::is_directory(a->source) ? import_image_set(a->source) : import_dfmf(a->source);
            if (a->tile_size.size() == 2) {
              d.tile_size[0] = a->tile_size[0];
              d.tile_size[1] = a->tile_size[1];
            }
            write_dataset(d, a->output);
            fmt::print("imported {}: {} lights x {} views, {}x{} texels, {}; wrote {}\n", a->source, d.lights.size(),
                       d.views.size(), d.width, d.height, d.votf.empty() ? "no VOTF" : "with VOTF", a->output);
          }};
}

}  // namespace brt
