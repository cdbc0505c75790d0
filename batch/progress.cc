#include "sagat/batch/progress.h"

#include <unistd.h>

#include <cmath>

namespace sagat::batch {
namespace {

std::string Duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char text[32];
  const long s = std::lround(seconds);
  if (s >= 3600) {
    std::snprintf(text, sizeof(text), "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(text, sizeof(text), "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof(text), "%lds", s);
  }
  return text;
}

}  // namespace

Progress::Progress(size_t total, size_t already_done, std::FILE* out, double log_interval_s,
                   std::string label)
    : total_(total),
      done_(already_done),
      done_at_start_(already_done),
      out_(out),
      terminal_(out != nullptr && ::isatty(::fileno(out))),
      log_interval_s_(log_interval_s),
      label_(std::move(label)),
      start_(Clock::now()),
      last_draw_(start_) {}

std::string Progress::Line() const {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double rate = elapsed > 0 ? (done_ - done_at_start_) / elapsed : 0;
  const double eta = rate > 0 ? (total_ - done_) / rate : NAN;
  char text[160];
  std::snprintf(text, sizeof(text), "%zu/%zu (%.1f %%)  %.2f /s  ETA %s  %zu failed", done_, total_,
                total_ ? 100.0 * done_ / total_ : 100.0, rate, Duration(eta).c_str(), failed_);
  return text;
}

void Progress::Draw(bool final) {
  if (!out_) return;
  if (terminal_) {
    const int width = 30;
    const int filled = total_ ? static_cast<int>(width * done_ / total_) : width;
    std::fprintf(out_, "\r[%s%s] %s", std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), Line().c_str());
    if (final) std::fprintf(out_, "\n");
  } else {
    std::fprintf(out_, "%s: %s\n", label_.c_str(), Line().c_str());
  }
  std::fflush(out_);
}

void Progress::Add(bool failed) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (failed) ++failed_;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  if (terminal_ ? since > 0.2 : since >= log_interval_s_) {
    last_draw_ = now;
    Draw(false);
  }
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  Draw(true);
}

}  // namespace sagat::batch
