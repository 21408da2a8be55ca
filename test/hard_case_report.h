// One machine-readable line per hard case, collected by
// scripts/hard_cases_doc.py into docs/HARD_CASES.md:
//   HARDCASE name=<id> outcome=stable|clean_stop|refused margin=<number>
//            what="<what the margin measures>" particles=<N> steps=<steps run>
// outcome: stable (ran to its end with a finite state and bounded overlaps),
// clean_stop (a SimulationError naming body and quantity ended it, state
// still finite), refused (a ConfigError naming the key and its bound, before
// the first step).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace rhizodem::test {

inline void reportHardCase(const std::string& name, const std::string& outcome, double margin,
                           const std::string& what, std::size_t particles, std::int64_t steps) {
  std::printf("HARDCASE name=%s outcome=%s margin=%.4g what=\"%s\" particles=%zu steps=%lld\n",
              name.c_str(), outcome.c_str(), margin, what.c_str(), particles,
              static_cast<long long>(steps));
  std::fflush(stdout);
  ::testing::Test::RecordProperty("hardcase_" + name, outcome + " margin=" + std::to_string(margin));
}

}  // namespace rhizodem::test
