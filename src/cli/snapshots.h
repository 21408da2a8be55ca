// grow --snapshots N: the particles, the contact network (with the parts of
// every contact's force) and the root every N steps, into OUTDIR/snapshots/
// as four CSV files with a step column (README.md "Snapshots"):
//   index.csv      step,time,particles,contacts,root_bodies,exact
//   particles.csv  step,id,x,y,theta,vx,vy,omega,radius
//   contacts.csv   step,kind,i,j,fn,fd,fc,ft,sliding,cx,cy,nx,ny,ax,ay,bx,by
//   root.csv       step,body,ax,ay,bx,by,radius
// Every number with 17 significant digits (the run's doubles, to the bit).
#pragma once

#include <cstdint>
#include <fstream>
#include <string>

#include "rhizodem/core/simulation.h"

namespace rhizodem::cli {

class SnapshotWriter {
 public:
  // Creates DIR/snapshots/ and its files (ConfigError if it cannot).
  explicit SnapshotWriter(const std::string& dir);
  // One snapshot of the current state; the contacts are those of this
  // step's force pass when it was recorded (exact = 1), else read off the
  // state (exact = 0: no dashpots, tangential = spring).
  void write(const Simulation& sim);
  std::int64_t count() const { return count_; }
  std::int64_t lastStep() const { return last_step_; }
  void flush();

 private:
  std::ofstream index_, particles_, contacts_, root_;
  std::int64_t count_ = 0, last_step_ = -1;
};

}  // namespace rhizodem::cli
