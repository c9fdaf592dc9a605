// Plausibility of a loaded robot (issue 23): what loads but cannot behave, found before any
// training. A URDF can be valid and still describe a 1e9 kg tip on a 1 kg body, or a joint too
// weak to lift what it carries: training then runs with exit 0 and learns nothing. Each finding
// is one line naming the link or joint, for `crawler inspect` and a warning before training.
// Warnings, not errors: the user may mean it (a deliberately weak joint), and a threshold is a
// judgement.
#pragma once

#include <string>
#include <vector>

#include "crawler/robot/robot_model.hpp"

namespace crawler::robot {

struct PlausibilityLimits {
  // a moving link heavier than this many times the rest of the moving robot together
  double mass_ratio = 100.0;
  // a link's inertia (trace, about its centre of mass) above this many times that of a solid
  // box of its collision shapes' bounding box and its mass: no mass inside that box can have it
  // (mass at the box's corners gives 3 times the solid box's)
  double inertia_above = 10.0;
  // ... or below this fraction of it: a point mass on a large shape, which the simulation
  // spins up without resistance
  double inertia_below = 1e-3;
  double gravity = 9.81;  // [m/s^2], for the efforts
};

// One line per finding: "link 'tip': weighs 1e+09 kg, ..." (no file name: callers add it).
//  - mass: a moving link heavier than mass_ratio times the rest of the moving robot;
//  - inertia: a link with collision shapes whose inertia trace is outside [inertia_below,
//    inertia_above] times that of a solid box of their bounding box and its mass;
//  - effort: a position-driven revolute or prismatic joint whose effort is below the largest
//    gravity torque (force) of what it carries, over every rotation about its axis (at the
//    URDF's zero pose, the robot upright): it cannot hold its own links up.
std::vector<std::string> plausibilityWarnings(const RobotModel& model,
                                              const PlausibilityLimits& limits = {});

}  // namespace crawler::robot
