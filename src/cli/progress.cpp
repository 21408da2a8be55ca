#include "progress.h"

#include <unistd.h>

#include <cstdio>

namespace rhizodem::cli {

ProgressLine::ProgressLine(bool quiet, double period_s)
    : quiet_(quiet), tty_(isatty(fileno(stderr)) != 0), period_(period_s),
      last_(std::chrono::steady_clock::now()), start_(last_) {}

void ProgressLine::operator()(const Progress& p) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double dt = std::chrono::duration<double>(now - last_).count();
  if (dt < (tty_ ? 0.25 : period_)) return;
  const double sps = (p.diag.step - last_step_) / dt;
  last_ = now;
  last_step_ = p.diag.step;
  const double eta = p.fraction > 0 ? p.wall_seconds * (1.0 - p.fraction) / p.fraction : 0.0;
  std::fprintf(stderr,
               "%s[%s] step %lld  t %.4g s  KE %.3e J  <v>/sqrt(g<d>) %.2e  overlap %.2e Rmin  "
               "%.0f steps/s  ETA <= %.0f s%s",
               tty_ ? "\r\033[K" : "", p.phase.c_str(), static_cast<long long>(p.diag.step),
               p.diag.time, p.diag.kinetic_energy, p.diag.mean_speed_ratio,
               p.diag.max_overlap_ratio, sps, eta, tty_ ? "" : "\n");
  open_ = tty_;
}

void ProgressLine::finish() {
  if (open_) std::fprintf(stderr, "\n");
  open_ = false;
}

}  // namespace rhizodem::cli
