// A progress line for long runs: phase, step, kinetic energy, speed, ETA.
// Rewritten in place on a terminal, one line every few seconds otherwise.
#pragma once

#include <chrono>
#include <string>

#include "rhizodem/core/sedimentation.h"

namespace rhizodem::cli {

class ProgressLine {
 public:
  explicit ProgressLine(bool quiet, double period_s = 2.0);
  void operator()(const Progress& p);
  void finish();  // ends an in-place line

 private:
  bool quiet_, tty_;
  double period_;
  bool open_ = false;
  std::chrono::steady_clock::time_point last_;
  std::chrono::steady_clock::time_point start_;
  std::int64_t last_step_ = 0;
};

}  // namespace rhizodem::cli
