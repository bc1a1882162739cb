#pragma once
// A progress line on stderr for long work: "label  42% ETA 3s". Nothing is printed for
// work that ends within a second. After that it is redrawn in place at most four times a
// second on a terminal; when stderr is not a terminal (CI, logs) a line is printed at every
// 25 % and at every step that reports a status. Safe to advance from several threads.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace brt {

class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::size_t steps = 1);
  // For iterative work: one step with a status shown after the percentage, e.g.
  // "error 0.0123"; off a terminal every such step gets its own line.
  void advance(const std::string& status);
  void finish();
  // Iterative work that stops early: the total becomes what is now known to be left
  // (done + `left`), so the ETA is based on work actually left, not on an iteration cap.
  void set_remaining(std::size_t left);

  // Globally silences every progress line (tests, --quiet).
  static void set_enabled(bool enabled);
  // A line of the program's log on stderr, from any thread: on a terminal it clears the
  // progress line first (which the next advance draws again below it).
  static void log(const std::string& line);

 private:
  void draw(std::size_t done, bool final, bool status_changed = false);

  std::string label_;
  std::atomic<std::size_t> total_;
  std::atomic<std::size_t> done_{0};
  std::mutex draw_mutex_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  int last_quarter_ = 0;
  std::string status_;
  bool finished_ = false;
  bool terminal_;
};

// Iterations until one improves by less than `tolerance`, if the improvement keeps
// shrinking by the ratio of the last two; `cap` when it does not shrink.
std::size_t iterations_until_converged(double previous_improvement, double improvement, double tolerance,
                                       std::size_t cap);

}  // namespace brt
