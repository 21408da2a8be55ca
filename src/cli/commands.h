// Subcommands of the ROS-free batch front end (rhizodem_cli).
#pragma once

#include <string>
#include <vector>

namespace rhizodem::cli {

using Args = std::vector<std::string>;

int prepare(const Args& args);   // prepare SCENE.yaml -o FILE [--resume] [--quiet]
int removal(const Args& args);   // removal SCENE.yaml -o PHI.csv [--sample FILE] [--checkpoint CKPT [--resume]] [--quiet]
int summary(const Args& args);   // summary FILE
int defaults(const Args& args);  // defaults: every scene key at this build's default
int check(const Args& args);     // check SCENE.yaml [--set K=V,… | --sets FILE]: the scene loads?
int benchRun(const Args& args);  // bench-run ... (see usage)
int benchAb(const Args& args);   // bench-ab ... (see usage)
int grow(const Args& args);      // grow SCENE.yaml --sample FILE -o OUTDIR [--set K=V,…] [--quiet]
                                 //   [--checkpoint-every S] [--resume]

// Exit status of a grow stopped by SIGTERM or SIGUSR1 after it wrote its
// checkpoint (EX_TEMPFAIL of sysexits.h: try again, with --resume).
constexpr int kExitCheckpointed = 75;

std::string usage();

}  // namespace rhizodem::cli
