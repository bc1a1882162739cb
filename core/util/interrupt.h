#pragma once
// Interrupted runs leave nothing half-written. Every temporary output (a file, or a folder
// being filled) is registered while it exists; on SIGINT or SIGTERM the handler removes
// what is registered, says so on stderr and exits with 130 (SIGINT) or 143 (SIGTERM).
// Files are removed with unlink(), folders by running rm -rf in a child process: both are
// safe to do from a signal handler, unlike walking a folder tree with the C++ library.
#include <string>

namespace brt {

// Installs the handler; `program` prefixes its message ("brt-render: interrupted ...").
void install_interrupt_cleanup(const char* program);

// Registers a temporary for removal on interruption; returns the slot for
// unregister_temporary (or -1 when the registry is full: the temporary is then not removed).
int register_temporary(const std::string& path, bool is_folder);
void unregister_temporary(int slot);

// A line the handler prints after its message (e.g. how to resume from a checkpoint it
// leaves in place); an empty note prints nothing.
void set_interrupt_note(const std::string& note);

// Holds SIGINT and SIGTERM back while in scope, on every thread (handled when it ends):
// for the renames that make a group of outputs appear together.
class DeferInterrupts {
 public:
  DeferInterrupts();
  ~DeferInterrupts();
  DeferInterrupts(const DeferInterrupts&) = delete;
  DeferInterrupts& operator=(const DeferInterrupts&) = delete;
};

}  // namespace brt
