// brt-compress: the offline tool. Fits SRBF lighting and compresses tensors into .brt
// assets. Built a second time with BRT_MPI as brt-compress-mpi, whose `transfer` runs on
// the processes of an MPI job (mpirun -np N brt-compress-mpi transfer ...).
#include <omp.h>

#include <CLI/CLI.hpp>

#include <fmt/format.h>

#include <cstdio>
#include <string>
#include <vector>

#include "compressor/commands.h"
#include "compressor/distributed/process_group.h"
#ifdef BRT_MPI
#include "compressor/distributed/mpi_process_group.h"
#endif
#include "core/util/error.h"
#include "core/util/finite_options.h"
#include "core/util/huge_page_malloc.h"
#include "core/util/interrupt.h"
#include "core/util/memory_budget.h"
#include "core/util/program.h"
#include "core/util/progress.h"

int main(int argc, char** argv) {
  brt::restart_with_huge_page_malloc("/proc/self/exe", argv);  // before MPI starts, before any allocation
#ifdef BRT_MPI
  brt::MpiProcessGroup processes(&argc, &argv);
  const std::string program = processes.count() > 1 ? fmt::format("brt-compress-mpi (process {} of {})",
                                                                   processes.index(), processes.count())
                                                     : "brt-compress-mpi";
#else
  brt::ProcessGroup& processes = brt::single_process();
  const std::string program = "brt-compress";
#endif
  CLI::App app{
      "brt-compress: fit SRBF lighting, compress tensors, and write brt asset files.\n"
      "Run 'brt-compress COMMAND --help' for the options of a command. brt-compress-mpi (built with Open MPI)\n"
      "runs `transfer` on the processes of an MPI job: mpirun -np N brt-compress-mpi transfer ..."};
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
#ifdef BRT_MPI
  app.set_version_flag("--version", std::string("brt-compress-mpi ") + BRT_VERSION);
#else
  app.set_version_flag("--version", std::string("brt-compress ") + BRT_VERSION);
#endif
  const brt::Invocation invocation{argc, argv, &processes};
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
                                              brt::add_scene_facts_command(app),
                                              brt::add_import_scene_command(app)};
  brt::refuse_non_finite_numbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  brt::Progress::set_enabled(!quiet && processes.leads());  // one progress display per job
  // What the others would print is process 0's (their errors still reach stderr).
  if (!processes.leads() && !std::freopen("/dev/null", "w", stdout)) return 1;
  brt::install_interrupt_cleanup("brt-compress");
  if (threads > 0) omp_set_num_threads(threads);
  brt::set_memory_limit_gb(memory_limit);
  const int code = brt::run_program(program.c_str(), [&] {
    for (const brt::Command& command : commands)
      if (command.app->parsed()) {
        if (processes.count() > 1 && command.app->get_name() != "transfer")
          throw brt::Error(fmt::format("{}: only `transfer` runs on several processes; run it with brt-compress",
                                       command.app->get_name()));
        command.run();
      }
    return 0;
  });
#ifdef BRT_MPI
  if (code != 0 && processes.count() > 1) processes.abort_job(code);  // the others would wait for this one
#endif
  return code;
}
