// rviz markers from the node graph's latest messages: pure functions, no node
// handles. Everything lies in the x–y plane of `frame_id` (y up); z only
// stacks the layers: particles and box, then force chains, root, arrow.
// Each marker has a fixed ns/id, so rviz replaces it in place; a piece with
// nothing to draw is sent as a DELETE of its ns/id.
#pragma once

#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>
#include <vector>

#include "rhizodem/ContactForces.h"
#include "rhizodem/ParticleStates.h"
#include "rhizodem/RootCapForce.h"
#include "rhizodem/RootState.h"

namespace rhizodem {

struct MarkerOptions {
  std::string frame_id = "map";
  double box_width = 0;            // [m]; 0: right wall at the particles' extent
  int disk_segments = 16;          // triangles per disk
  double color_percentile = 95;    // top of the colour scale: this percentile of the
                                   // per-particle mean normal forces (particles with contacts)
  double color_force = 0;          // [N]; > 0 fixes the top of the colour scale instead
  double chain_width = 2.5e-4;     // [m], line width of the weakest chain class
  double arrow_scale = 2e-3;       // [m/N], cap-force arrow length per newton
  double arrow_max_length = 0.04;  // [m], longer arrows are cut to this
};

// The latest message of each topic; a null pointer is a topic not heard yet.
struct LatestMessages {
  ParticleStates::ConstPtr particles;
  ContactForces::ConstPtr contacts;
  RootState::ConstPtr root;
  RootCapForce::ConstPtr cap_force;
};

// Marker namespaces (ids: 0, chains 0…kChainClasses−1, root 0 strip / 1 joints / 2 seed).
namespace marker_ns {
constexpr const char* kParticles = "particles";
constexpr const char* kChains = "force_chains";
constexpr const char* kRoot = "root";
constexpr const char* kCapForce = "cap_force";
constexpr const char* kBox = "box";
}  // namespace marker_ns

// Force chains: class k holds the contacts with |normal force| ≥ 2^k × the
// mean |normal force| (and below 2^(k+1) × the mean but for the last class),
// drawn with line width (k + 1) × chain_width; weaker contacts are not drawn.
constexpr int kChainClasses = 3;
// Class of a contact, −1 when it is weaker than the mean (or the mean is 0).
int chainClass(double normal_force, double mean_normal_force);

// Mean |normal force| each of n particles carries over its contacts (0 for
// none); contacts naming a particle outside [0, n) are skipped.
std::vector<double> meanNormalForces(std::size_t n, const ContactForces& c);
// Nearest-rank percentile p ∈ (0, 100] of the values; 0 for none.
double percentile(std::vector<double> values, double p);
// Colour ramp of t = force / reference, clamped to [0, 1]:
// light grey (0) → orange (0.5) → dark red (1). Green and blue fall with t.
std_msgs::ColorRGBA forceColor(double t);
// Rim vertices of a disk are this fraction of its centre colour, so that
// touching disks of one colour stay apart.
constexpr double kDiskRimShade = 0.65;

// The pieces (the particles' arrays must have equal lengths, a contact
// message's too; otherwise they throw ConfigError).
visualization_msgs::Marker particleMarker(const ParticleStates& p, const ContactForces* c,
                                          const MarkerOptions& o);
std::vector<visualization_msgs::Marker> chainMarkers(const ParticleStates& p,
                                                     const ContactForces& c,
                                                     const MarkerOptions& o);
std::vector<visualization_msgs::Marker> rootMarkers(const RootState& r, const MarkerOptions& o);
// Arrow from the tip along (force_x, force_y), length
// min(arrow_scale·|F|, arrow_max_length); a zero force deletes it.
visualization_msgs::Marker capForceMarker(const RootCapForce& c, const MarkerOptions& o);
// Floor and walls: x from 0 to the box width, up to the top of the highest particle.
visualization_msgs::Marker boxMarker(const ParticleStates& p, const MarkerOptions& o);

// Every piece the messages at hand allow.
visualization_msgs::MarkerArray buildMarkers(const LatestMessages& m, const MarkerOptions& o);

}  // namespace rhizodem
