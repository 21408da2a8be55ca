// The one seam between the ROS-free core and ROS messages: every conversion
// lives here (cartographer_ros msg_conversion pattern), with round-trip tests.
#pragma once

#include <ros/time.h>

#include <cstdint>
#include <vector>

#include "rhizodem/ContactForces.h"
#include "rhizodem/RootGrowthCommand.h"
#include "rhizodem/RootGrowthRequest.h"
#include "rhizodem/ParticleStates.h"
#include "rhizodem/RootCapForce.h"
#include "rhizodem/RootState.h"
#include "rhizodem/SoilDiagnostics.h"
#include "rhizodem/core/contact_report.h"
#include "rhizodem/core/diagnostics.h"
#include "rhizodem/core/growth_rules.h"
#include "rhizodem/core/particles.h"
#include "rhizodem/core/root.h"

namespace rhizodem {

// Sim time of a step: step·δt, never zero (ROS reads a zero time as "unset").
ros::Time simTime(std::int64_t step, double dt);

ParticleStates toMsg(const Particles& p, std::int64_t step, const ros::Time& stamp);
// Positions, rotations, velocities, spins and radii; masses from `density`.
Particles fromMsg(const ParticleStates& m, double density);

// Every contact with its parts, and whether they are the force pass's.
ContactForces toMsg(const ContactNetwork& net, std::int64_t step, const ros::Time& stamp);
ContactNetwork fromMsg(const ContactForces& m);

RootCapForce toMsg(const CapForce& c, const ros::Time& stamp);
CapForce fromMsg(const RootCapForce& m, double time);

RootState toMsg(const Root& r, std::int64_t step, const ros::Time& stamp);

SoilDiagnostics toMsg(const Diagnostics& d, const ros::Time& stamp);

// The soil_sim <-> root_growth protocol.
RootGrowthRequest toMsg(const GrowthRequest& r, const ros::Time& stamp);
GrowthRequest fromMsg(const RootGrowthRequest& m);
RootGrowthCommand toMsg(const GrowthCommand& c, const ros::Time& stamp);
GrowthCommand fromMsg(const RootGrowthCommand& m);

}  // namespace rhizodem
