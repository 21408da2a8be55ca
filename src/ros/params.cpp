#include "rhizodem/ros/params.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace rhizodem {
namespace {

// The shortest text that reads back as v ("0.1", not "0.10000000000000001").
std::string num(double v) {
  std::ostringstream os;
  for (int p = 1; p <= 17; ++p) {
    os.str("");
    os.precision(p);
    os << v;
    if (!std::isfinite(v) || std::strtod(os.str().c_str(), nullptr) == v) break;
  }
  return os.str();
}

}  // namespace

std::string paramText(XmlRpc::XmlRpcValue v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeString: return "'" + static_cast<std::string>(v) + "'";
    case XmlRpc::XmlRpcValue::TypeBoolean: return static_cast<bool>(v) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt: return std::to_string(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: return num(static_cast<double>(v));
    default: return "'" + v.toXml() + "'";
  }
}

std::string ParamReader::name(const std::string& key) const {
  return pnh_.getNamespace() + "/" + key;
}

void ParamReader::fail(const std::string& key, const std::string& what) const {
  throw ParamError("parameter " + name(key) + " " + what);
}

double ParamReader::number(const std::string& key, double def, double lo, double hi,
                           const std::string& unit, bool above_lo) {
  read_.push_back(key);
  const std::string range =
      (above_lo ? "(" : "[") + num(lo) + ", " + num(hi) + "]" + (unit.empty() ? "" : " " + unit);
  double v = def;
  XmlRpc::XmlRpcValue x;
  if (pnh_.getParam(key, x)) {
    if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) v = static_cast<double>(x);
    else if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) v = static_cast<int>(x);
    else fail(key, "= " + paramText(x) + ": expected a number in " + range);
  }
  if (!std::isfinite(v) || v < lo || (above_lo && v == lo) || v > hi)
    fail(key, "= " + num(v) + ": allowed " + range);
  record_.push_back(key + ": " + num(v));
  return v;
}

std::optional<double> ParamReader::optionalNumber(const std::string& key,
                                                  const std::string& allowed,
                                                  const std::string& unit) {
  read_.push_back(key);
  XmlRpc::XmlRpcValue x;
  if (!pnh_.getParam(key, x)) return std::nullopt;
  double v = 0.0;
  if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) v = static_cast<double>(x);
  else if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) v = static_cast<int>(x);
  else fail(key, "= " + paramText(x) + ": expected a number in " + allowed + " " + unit);
  record_.push_back(key + ": " + num(v));
  return v;
}

int ParamReader::integer(const std::string& key, int def, int lo, int hi) {
  read_.push_back(key);
  int v = def;
  XmlRpc::XmlRpcValue x;
  if (pnh_.getParam(key, x)) {
    if (x.getType() != XmlRpc::XmlRpcValue::TypeInt)
      fail(key, "= " + paramText(x) + ": expected an integer in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "]");
    v = static_cast<int>(x);
  }
  if (v < lo || v > hi)
    fail(key, "= " + std::to_string(v) + ": allowed [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
  record_.push_back(key + ": " + std::to_string(v));
  return v;
}

bool ParamReader::flag(const std::string& key, bool def) {
  read_.push_back(key);
  bool v = def;
  XmlRpc::XmlRpcValue x;
  if (pnh_.getParam(key, x)) {
    if (x.getType() != XmlRpc::XmlRpcValue::TypeBoolean)
      fail(key, "= " + paramText(x) + ": expected true or false");
    v = static_cast<bool>(x);
  }
  record_.push_back(key + ": " + (v ? "true" : "false"));
  return v;
}

std::string ParamReader::text(const std::string& key, const std::string& def, bool required) {
  read_.push_back(key);
  std::string v = def;
  XmlRpc::XmlRpcValue x;
  if (pnh_.getParam(key, x)) {
    if (x.getType() != XmlRpc::XmlRpcValue::TypeString) fail(key, "= " + paramText(x) + ": expected a string");
    v = static_cast<std::string>(x);
  }
  if (required && v.empty()) fail(key, "is required (not set or empty)");
  record_.push_back(key + ": '" + v + "'");
  return v;
}

std::string ParamReader::existingFile(const std::string& key) {
  const std::string path = text(key, "", true);
  if (!std::ifstream(path)) fail(key, "= '" + path + "': no readable file there");
  return path;
}

void ParamReader::rejectUnknown() const {
  std::vector<std::string> all;
  if (!pnh_.getParamNames(all)) return;
  const std::string prefix = pnh_.getNamespace() + "/";
  for (const std::string& p : all) {
    if (p.rfind(prefix, 0) != 0) continue;
    std::string key = p.substr(prefix.size());
    key = key.substr(0, key.find('/'));
    if (std::find(read_.begin(), read_.end(), key) == read_.end()) {
      std::string known;
      for (const std::string& k : read_) known += (known.empty() ? "" : ", ") + k;
      throw ParamError("unknown parameter " + prefix + key + " (this node reads: " + known + ")");
    }
  }
}

}  // namespace rhizodem
