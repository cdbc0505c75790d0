#pragma once
/// @file
/// Progress of a long batch: a bar with rate and ETA on a terminal, a log line every few seconds
/// otherwise, nothing when quiet. Thread-safe.

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace sagat::batch {

class Progress {
 public:
  /// @param[in] total items in the batch; `already_done` of them were finished before (resume).
  /// @param[in] out where to draw (stderr); a terminal gets the bar. Nullable: quiet.
  /// @param[in] label starts each log line, e.g. "sagat score".
  Progress(size_t total, size_t already_done, std::FILE* out, double log_interval_s = 10.0,
           std::string label = "sagat batch");
  /// Counts one finished item.
  void Add(bool failed);
  /// Draws the final state and ends the line.
  void Finish();
  /// The line drawn (for tests): "120/1000 (12.0 %)  3.4 /s  ETA 4m10s  2 failed".
  std::string Line() const;

 private:
  void Draw(bool final);
  using Clock = std::chrono::steady_clock;
  size_t total_, done_, done_at_start_, failed_ = 0;
  std::FILE* out_;
  bool terminal_;
  double log_interval_s_;
  std::string label_;
  Clock::time_point start_, last_draw_;
  mutable std::mutex mutex_;
};

}  // namespace sagat::batch
