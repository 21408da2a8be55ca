// rhizodem_cli: prepares and inspects soil samples without ROS.
#include <cstdio>
#include <exception>
#include <map>

#include "commands.h"
#include "rhizodem/core/errors.h"

int main(int argc, char** argv) {
  using namespace rhizodem;
  const std::map<std::string, int (*)(const cli::Args&)> commands = {
      {"prepare", cli::prepare},
      {"removal", cli::removal},
      {"summary", cli::summary},
      {"defaults", cli::defaults},
      {"check", cli::check},
      {"bench-run", cli::benchRun},
      {"bench-ab", cli::benchAb},
      {"grow", cli::grow},
  };
  if (argc < 2 || !commands.count(argv[1])) {
    if (argc >= 2 && std::string(argv[1]) != "help")
      std::fprintf(stderr, "rhizodem_cli: unknown command '%s'\n", argv[1]);
    std::fputs(cli::usage().c_str(), stderr);
    return argc < 2 || std::string(argv[1]) == "help" ? 0 : 2;
  }
  // roslaunch appends __name:=… and __log:=… when it starts the CLI as a node.
  cli::Args args;
  for (int k = 2; k < argc; ++k)
    if (std::string(argv[k]).rfind("__", 0) != 0 || std::string(argv[k]).find(":=") == std::string::npos)
      args.emplace_back(argv[k]);
  try {
    return commands.at(argv[1])(args);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "\nrhizodem: error: %s\n", e.what());
    return 2;
  } catch (const SimulationError& e) {
    std::fprintf(stderr, "\nrhizodem: run stopped: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    // A file system or memory failure, or a bug: said, not an abort.
    std::fprintf(stderr, "\nrhizodem: error: %s\n", e.what());
    return 1;
  }
}
