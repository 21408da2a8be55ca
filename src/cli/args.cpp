#include "args.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "commands.h"
#include "rhizodem/core/errors.h"

namespace rhizodem::cli {

double Parsed::num(const std::string& k, double def) const {
  if (!has(k)) return def;
  const std::string& s = opt.at(k);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end) throw ConfigError("option --" + k + " = '" + s + "' is not a number");
  return v;
}

SceneOverrides Parsed::overrides() const {
  SceneOverrides o;
  std::string list = get("set");
  while (!list.empty()) {
    const std::string item = list.substr(0, list.find(','));
    list = item.size() < list.size() ? list.substr(item.size() + 1) : "";
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw ConfigError("option --set: '" + item + "' is not section.key=value");
    Parsed one;
    one.opt["set " + item.substr(0, eq)] = item.substr(eq + 1);
    o.emplace_back(item.substr(0, eq), one.num("set " + item.substr(0, eq), 0.0));
  }
  return o;
}

void checkWritable(const std::string& path, const std::string& option) {
  const std::string probe = path + ".tmp";
  const bool existed = std::filesystem::exists(probe);
  errno = 0;
  if (!std::ofstream(probe, std::ios::app))
    throw ConfigError("option " + option + " '" + path + "': cannot write there (" +
                      (errno ? std::strerror(errno) : "open failed") + "); nothing was run");
  if (!existed) std::filesystem::remove(probe);
}

Replacing replacing(const Parsed& a, const char* cmd) {
  Replacing r{a.has("resume"), a.has("overwrite")};
  if (r.resume && r.overwrite)
    throw ConfigError(std::string(cmd) + ": --resume and --overwrite together: --resume goes on "
                      "from the checkpoint, --overwrite starts over; give one");
  return r;
}

void refuseToReplace(const Replacing& r, const char* cmd, const std::string& what,
                     const std::string& checkpoint, const std::vector<std::string>& outputs) {
  if (r.resume || r.overwrite) return;
  const auto there = [](const std::string& path) {
    std::error_code ec;
    return std::filesystem::exists(path, ec);
  };
  if (!checkpoint.empty() && there(checkpoint))
    throw ConfigError(std::string(cmd) + ": '" + checkpoint + "' is the checkpoint of a " + what +
                      " that has not finished: --resume goes on from it, --overwrite starts " +
                      "over (the checkpoint and the outputs are replaced); nothing was changed");
  std::string found;
  for (const std::string& o : outputs)
    if (there(o)) found += (found.empty() ? "'" : ", '") + o + "'";
  if (!found.empty())
    throw ConfigError(std::string(cmd) + ": " + found + " already there: --overwrite replaces " +
                      (found.find(", ") == std::string::npos ? "it" : "them") +
                      ", or write elsewhere; nothing was changed");
}

Parsed parse(const std::vector<std::string>& args, const std::vector<std::string>& valued,
             const std::vector<std::string>& flags, std::size_t npos, const char* cmd) {
  Parsed p;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    const std::string key = a == "-o" ? "out" : (a.rfind("--", 0) == 0 ? a.substr(2) : "");
    if (key.empty()) {
      p.pos.push_back(a);
      continue;
    }
    if (std::find(flags.begin(), flags.end(), key) != flags.end()) {
      p.opt[key] = "1";
    } else if (std::find(valued.begin(), valued.end(), key) != valued.end()) {
      if (k + 1 >= args.size())
        throw ConfigError(std::string(cmd) + ": option " + a + " needs a value");
      const std::string& value = args[++k];
      if (!p.has(key))
        p.opt[key] = value;
      else if (key == "set")  // --set a=1 --set b=2 is --set a=1,b=2
        p.opt[key] += "," + value;
      else
        throw ConfigError(std::string(cmd) + ": option " + a + " given twice ('" + p.opt[key] +
                          "' and '" + value + "')");
    } else {
      throw ConfigError(std::string(cmd) + ": unknown option '" + a + "'\n" + usage());
    }
  }
  if (p.pos.size() != npos)
    throw ConfigError(std::string(cmd) + ": expected " + std::to_string(npos) +
                      " positional argument(s), got " + std::to_string(p.pos.size()) + "\n" +
                      usage());
  return p;
}

}  // namespace rhizodem::cli
