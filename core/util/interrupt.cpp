#include "core/util/interrupt.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstring>

namespace brt {
namespace {

constexpr int kSlots = 256;
constexpr std::size_t kPathBytes = 4096;

// A slot is free (0), being written (1) or holds a temporary (2); the handler reads only 2.
struct Slot {
  std::atomic<int> state{0};
  bool folder = false;
  char path[kPathBytes];
};
Slot g_slots[kSlots];
const char* g_program = "brt";
// While a DeferInterrupts is alive (on any thread) a signal only records itself; the last
// DeferInterrupts to end handles it. A signal mask would only cover the calling thread,
// and any idle OpenMP worker can receive a process-directed signal.
std::atomic<int> g_deferred{0};
std::atomic<int> g_pending{0};
char g_note[kPathBytes] = "";

void say(const char* text) {
  const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)ignored;
}

void remove_folder(const char* path) {
  const pid_t child = ::fork();
  if (child == 0) {
    ::execl("/bin/rm", "rm", "-rf", "--", path, static_cast<char*>(nullptr));
    ::_exit(127);
  }
  if (child > 0) {
    int status = 0;
    ::waitpid(child, &status, 0);
  }
}

extern "C" void on_interrupt(int signal) {
  if (g_deferred.load() > 0) {
    g_pending.store(signal);
    return;
  }
  int removed = 0;
  for (Slot& slot : g_slots) {
    if (slot.state.load() != 2) continue;
    if (slot.folder)
      remove_folder(slot.path);
    else
      ::unlink(slot.path);
    ++removed;
  }
  say(g_program);
  say(signal == SIGINT ? ": interrupted" : ": terminated");
  say(removed > 0 ? "; partial outputs removed, nothing was written\n" : "\n");
  say(g_note);
  ::_exit(128 + signal);
}

}  // namespace

void install_interrupt_cleanup(const char* program) {
  g_program = program;
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

int register_temporary(const std::string& path, bool is_folder) {
  if (path.size() + 1 > kPathBytes) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].folder = is_folder;
    g_slots[i].state.store(2);
    return i;
  }
  return -1;
}

void unregister_temporary(int slot) {
  if (slot >= 0 && slot < kSlots) g_slots[slot].state.store(0);
}

void set_interrupt_note(const std::string& note) {
  DeferInterrupts hold;  // the handler never reads a half-copied note
  const std::size_t n = std::min(note.size(), kPathBytes - 2);
  std::memcpy(g_note, note.data(), n);
  g_note[n] = n > 0 ? '\n' : '\0';
  g_note[n + 1] = '\0';
}

DeferInterrupts::DeferInterrupts() { ++g_deferred; }

DeferInterrupts::~DeferInterrupts() {
  if (--g_deferred == 0) {
    const int signal = g_pending.exchange(0);
    if (signal != 0) on_interrupt(signal);
  }
}

}  // namespace brt
