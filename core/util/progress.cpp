#include "core/util/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

namespace brt {
namespace {
std::atomic<bool> g_enabled{true};
}

void Progress::set_enabled(bool enabled) { g_enabled = enabled; }

void Progress::log(const std::string& line) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  fmt::print(stderr, "{}{}\n", ::isatty(STDERR_FILENO) ? "\r\033[K" : "", line);
  std::fflush(stderr);
}

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)),
      total_(total == 0 ? 1 : total),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_),
      terminal_(::isatty(STDERR_FILENO) != 0) {}

Progress::~Progress() { finish(); }

void Progress::advance(std::size_t steps) {
  const std::size_t done = done_.fetch_add(steps) + steps;
  if (!g_enabled) return;
  std::unique_lock<std::mutex> lock(draw_mutex_, std::try_to_lock);
  if (lock.owns_lock()) draw(done, false);
}

void Progress::advance(const std::string& status) {
  const std::size_t done = done_.fetch_add(1) + 1;
  if (!g_enabled) return;
  std::lock_guard<std::mutex> lock(draw_mutex_);
  status_ = status;
  draw(done, false, true);
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(draw_mutex_);
  if (finished_) return;
  finished_ = true;
  if (g_enabled && done_ > 0) draw(total_, true);
}

void Progress::set_remaining(std::size_t left) { total_ = std::max<std::size_t>(1, done_ + left); }

std::size_t iterations_until_converged(double previous_improvement, double improvement, double tolerance,
                                       std::size_t cap) {
  if (!(improvement > tolerance)) return 0;
  const double ratio = improvement / previous_improvement;
  if (!(ratio > 0 && ratio < 1)) return cap;
  const double n = std::ceil(std::log(tolerance / improvement) / std::log(ratio));
  return std::min<std::size_t>(cap, static_cast<std::size_t>(std::max(1.0, n)));
}

void Progress::draw(std::size_t done, bool final, bool status_changed) {
  const auto now = std::chrono::steady_clock::now();
  const double fraction = std::min(1.0, double(done) / double(total_));
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const int quarter = static_cast<int>(fraction * 4);
  // Work that ends within a second is not worth a line.
  if (elapsed < 1.0) return;
  if (terminal_) {
    if (!final && now - last_draw_ < std::chrono::milliseconds(250)) return;
  } else if (!final && !status_changed && quarter <= last_quarter_) {
    return;
  }
  last_draw_ = now;
  last_quarter_ = quarter;
  const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
  std::string line = final ? fmt::format("{}  done in {:.1f}s", label_, elapsed)
                           : fmt::format("{}  {:3.0f}% ETA {:.0f}s", label_, 100 * fraction, eta);
  if (!status_.empty()) line += "  " + status_;
  if (terminal_)
    fmt::print(stderr, "\r\033[K{}{}", line, final ? "\n" : "");
  else
    fmt::print(stderr, "{}\n", line);
  std::fflush(stderr);
}

}  // namespace brt
