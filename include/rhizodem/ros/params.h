// Reading a node's private parameters once, at start, with validation: a
// wrong type, a value out of range or an unknown ~key is a ParamError naming
// the parameter, the value and what is allowed. Nodes throw it from their
// constructor, before they advertise anything; `main` prints it and exits 1.
#pragma once

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rhizodem {

struct ParamError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A parameter value as the user wrote it: 'text', true, 42, 0.25 (17 digits).
std::string paramText(XmlRpc::XmlRpcValue v);

class ParamReader {
 public:
  explicit ParamReader(const ros::NodeHandle& pnh) : pnh_(pnh) {}

  // In [lo, hi], or in (lo, hi] with `above_lo` (hi may be infinity).
  double number(const std::string& key, double def, double lo, double hi, const std::string& unit,
                bool above_lo = false);
  // Unset: nothing (the scene file's value stays). Set: a number, which the
  // scene it overrides range-checks; `allowed` (that key's range) and `unit`
  // say what is expected when it is not a number.
  std::optional<double> optionalNumber(const std::string& key, const std::string& allowed,
                                       const std::string& unit);
  int integer(const std::string& key, int def, int lo, int hi);
  bool flag(const std::string& key, bool def);
  // `required`: an empty or missing value is an error.
  std::string text(const std::string& key, const std::string& def, bool required = false);
  // A file that must exist and be readable.
  std::string existingFile(const std::string& key);

  // Every private parameter that was not read is an error (a typo would
  // otherwise silently do nothing). Call after reading them all.
  void rejectUnknown() const;
  // "~key: value" lines of everything read, for the bag's record of the run.
  const std::vector<std::string>& record() const { return record_; }

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  std::string name(const std::string& key) const;

  ros::NodeHandle pnh_;
  std::vector<std::string> read_;
  std::vector<std::string> record_;
};

}  // namespace rhizodem
