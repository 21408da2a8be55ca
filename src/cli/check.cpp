// check: whether a scene file loads with overrides (every key known, every
// value within its range, only the sections its kind takes), without running
// anything. With --sets FILE, one override list per line of FILE (an empty
// line: none), read in one process: a sweep checks all its points at once.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "args.h"
#include "commands.h"
#include "rhizodem/core/errors.h"
#include "rhizodem/io/scene_yaml.h"

namespace rhizodem::cli {

int check(const Args& args) {
  const Parsed a = parse(args, {"set", "sets"}, {}, 1, "check");
  if (a.has("set") && a.has("sets"))
    throw ConfigError("check: --set and --sets: give one (one override list, or a file of them)");
  std::vector<std::string> lists;
  if (a.has("sets")) {
    std::ifstream in(a.get("sets"));
    if (!in) throw ConfigError("check: cannot read the override lists '" + a.get("sets") + "'");
    for (std::string line; std::getline(in, line);) lists.push_back(line);
  } else {
    lists.push_back(a.get("set"));
  }
  int refused = 0;
  for (const std::string& list : lists) {
    Parsed one;
    if (!list.empty()) one.opt["set"] = list;
    try {
      loadScene(a.pos[0], one.overrides());
      std::printf("ok\n");
    } catch (const ConfigError& e) {
      std::string why = e.what();
      for (char& c : why)
        if (c == '\n') c = ' ';
      std::printf("refused: %s\n", why.c_str());
      ++refused;
    }
  }
  return refused ? 2 : 0;
}

}  // namespace rhizodem::cli
