#pragma once
// The subcommands of brt-compress. Each registers its options on the parent app and returns
// the action to run once parsing succeeded; actions throw brt::Error on bad input. CLI11
// (2.1, header-only: about 3 s of parsing per file) is declared here, not included: only the
// files that register options include it.
#include <functional>

namespace CLI {
class App;
}

namespace brt {

class ProcessGroup;

struct Invocation {
  int argc;
  const char* const* argv;
  ProcessGroup* processes = nullptr;  // brt-compress-mpi's (transfer); null: this process alone
};

struct Command {
  CLI::App* app;
  std::function<void()> run;
};

Command add_light_command(CLI::App& parent, const Invocation& invocation);
Command add_sky_command(CLI::App& parent);
Command add_info_command(CLI::App& parent);
Command add_tensor_command(CLI::App& parent, const Invocation& invocation);
Command add_decompress_command(CLI::App& parent);
Command add_meso_command(CLI::App& parent);
Command add_import_command(CLI::App& parent);
Command add_material_command(CLI::App& parent, const Invocation& invocation);
Command add_mesh_command(CLI::App& parent, const Invocation& invocation);
Command add_transfer_command(CLI::App& parent, const Invocation& invocation);
Command add_scene_facts_command(CLI::App& parent);
Command add_import_scene_command(CLI::App& parent);

}  // namespace brt
