#include "snapshots.h"

#include <filesystem>

#include "rhizodem/core/contact_report.h"
#include "rhizodem/core/errors.h"

namespace rhizodem::cli {
namespace {

void open(std::ofstream& out, const std::string& path, const char* header) {
  out.open(path);
  if (!out) throw ConfigError("cannot write '" + path + "'");
  out.precision(17);
  out << header << "\n";
}

}  // namespace

SnapshotWriter::SnapshotWriter(const std::string& dir) {
  const std::string d = dir + "/snapshots";
  std::error_code ec;
  std::filesystem::create_directories(d, ec);
  if (ec) throw ConfigError("cannot create '" + d + "': " + ec.message());
  open(index_, d + "/index.csv", "step,time,particles,contacts,root_bodies,exact");
  open(particles_, d + "/particles.csv", "step,id,x,y,theta,vx,vy,omega,radius");
  open(contacts_, d + "/contacts.csv", "step,kind,i,j,fn,fd,fc,ft,sliding,cx,cy,nx,ny,ax,ay,bx,by");
  open(root_, d + "/root.csv", "step,body,ax,ay,bx,by,radius");
}

void SnapshotWriter::write(const Simulation& sim) {
  const std::int64_t step = sim.stepCount();
  if (step == last_step_) return;
  const Particles& p = sim.particles();
  const ContactNetwork net = contactNetwork(sim);
  const std::size_t bodies = sim.hasRoot() ? sim.root().bodies.size() : 0;
  index_ << step << "," << sim.time() << "," << p.size() << "," << net.contacts.size() << ","
         << bodies << "," << (net.exact ? 1 : 0) << "\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    particles_ << step << "," << i << "," << p.x(0, i) << "," << p.x(1, i) << "," << p.theta[i]
               << "," << p.v(0, i) << "," << p.v(1, i) << "," << p.omega[i] << "," << p.radius[i]
               << "\n";
  for (const ContactRecord& c : net.contacts)
    contacts_ << step << "," << contactKindName(c.kind) << "," << c.i << "," << c.j << "," << c.fn
              << "," << c.fd << "," << c.fc << "," << c.ft << "," << (c.sliding ? 1 : 0) << ","
              << c.cx << "," << c.cy << "," << c.nx << "," << c.ny << "," << c.ax << "," << c.ay
              << "," << c.bx << "," << c.by << "\n";
  if (bodies) {
    const Root& r = sim.root();
    for (std::size_t b = 0; b < bodies; ++b) {
      const Eigen::Vector2d a = r.bodies[b].start(), e = r.bodies[b].end();
      root_ << step << "," << b << "," << a.x() << "," << a.y() << "," << e.x() << "," << e.y()
            << "," << r.radius() << "\n";
    }
  }
  ++count_;
  last_step_ = step;
}

void SnapshotWriter::flush() {
  for (std::ofstream* f : {&index_, &particles_, &contacts_, &root_}) f->flush();
}

}  // namespace rhizodem::cli
