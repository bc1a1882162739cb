// brt-compress: the offline tool. Fits SRBF lighting and compresses tensors into .brt
// assets.
#include <omp.h>

#include <CLI/CLI.hpp>

#include <fmt/format.h>

#include <vector>

#include "compressor/commands.h"
#include "core/util/error.h"
#include "core/util/finite_options.h"
#include "core/util/interrupt.h"
#include "core/util/memory_budget.h"
#include "core/util/program.h"
#include "core/util/progress.h"

int main(int argc, char** argv) {
  CLI::App app{
      "brt-compress: fit SRBF lighting, compress tensors, and write brt asset files.\n"
      "Run 'brt-compress COMMAND --help' for the options of a command."};
  app.require_subcommand(1);
  bool quiet = false;
  int threads = 0;
  app.add_flag("-q,--quiet", quiet, "no progress lines on stderr");
  app.add_option("--threads", threads, "worker threads (default: all cores); results do not depend on it")
      ->check(CLI::Range(1, 1024));
  double memory_limit = 0;
  app.add_option("--memory-limit", memory_limit,
                 "GB of memory a command may use, checked before large allocations (default: what this machine has "
                 "available)")
      ->check(CLI::PositiveNumber);
  app.fallthrough();  // global options may also follow the command
  app.set_version_flag("--version", std::string("brt-compress ") + BRT_VERSION);
  const brt::Invocation invocation{argc, argv};
  const std::vector<brt::Command> commands = {brt::add_light_command(app, invocation),
                                              brt::add_sky_command(app),
                                              brt::add_info_command(app),
                                              brt::add_tensor_command(app, invocation),
                                              brt::add_decompress_command(app),
                                              brt::add_meso_command(app),
                                              brt::add_import_command(app),
                                              brt::add_material_command(app, invocation),
                                              brt::add_mesh_command(app, invocation),
                                              brt::add_transfer_command(app, invocation),
                                              brt::add_scene_facts_command(app)};
  brt::refuse_non_finite_numbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  brt::Progress::set_enabled(!quiet);
  brt::install_interrupt_cleanup("brt-compress");
  if (threads > 0) omp_set_num_threads(threads);
  brt::set_memory_limit_gb(memory_limit);
  return brt::run_program("brt-compress", [&] {
    for (const brt::Command& command : commands)
      if (command.app->parsed()) command.run();
    return 0;
  });
}
