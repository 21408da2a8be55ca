// Command-line arguments of the batch subcommands: positional arguments,
// `--key value` options, `--flag`s and `-o FILE`; unknown options are errors.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "rhizodem/io/scene_yaml.h"

namespace rhizodem::cli {

struct Parsed {
  std::vector<std::string> pos;
  std::map<std::string, std::string> opt;
  bool has(const std::string& k) const { return opt.count(k) != 0; }
  std::string get(const std::string& k, const std::string& def = "") const {
    return has(k) ? opt.at(k) : def;
  }
  // A number option; ConfigError naming the option and the value if it is not one.
  double num(const std::string& k, double def) const;
  // --set section.key=value[,section.key=value…] as scene overrides (--set
  // may be repeated; the items add up, the last of a key wins).
  SceneOverrides overrides() const;
};

// Before a long run: whether the file `path`, which `option` names, can be
// written where the run will write it (a sample goes to path.tmp first, then
// is renamed); ConfigError naming the option, the path and the reason if not.
void checkWritable(const std::string& path, const std::string& option);

// What an earlier run left where this one writes is not replaced unless the
// command was told what to do with it (`resume`: go on from `checkpoint`, or
// start over if there is none; `overwrite`: replace it all). Otherwise
// ConfigError, before any work: the checkpoint of a `what` that has not
// finished (give --resume or --overwrite), or the outputs that are already
// there (--overwrite), each named. An empty `checkpoint`: the command keeps
// none. Both flags together are refused too (`replacing`).
struct Replacing {
  bool resume = false, overwrite = false;
};
Replacing replacing(const Parsed& a, const char* cmd);
void refuseToReplace(const Replacing& r, const char* cmd, const std::string& what,
                     const std::string& checkpoint, const std::vector<std::string>& outputs);

// `valued`: options that take a value ("out" is -o); `flags`: options without.
// `npos`: the number of positional arguments required.
Parsed parse(const std::vector<std::string>& args, const std::vector<std::string>& valued,
             const std::vector<std::string>& flags, std::size_t npos, const char* cmd);

}  // namespace rhizodem::cli
