// The two kinds of failure a user can meet: a bad input (scene, sample,
// parameter) and a run that went unstable. Both carry a message that names
// what, where and what is allowed.
#pragma once

#include <stdexcept>
#include <string>

namespace rhizodem {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rhizodem
