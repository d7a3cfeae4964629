// Small MuJoCo look-ups and poses shared by the behaviours. Internal.
#ifndef BODYSCHEMA_SRC_SIM_MODEL_HELPERS_HPP_
#define BODYSCHEMA_SRC_SIM_MODEL_HELPERS_HPP_

#include <mujoco/mujoco.h>

#include <numbers>
#include <string>

namespace bodyschema::sim {

inline constexpr double kPi = std::numbers::pi;

// `a` wrapped into [-pi, pi].
double WrapAngle(double a);

// The free joint of a body: where its pose lives in qpos and qvel.
struct FreeJoint {
  int qpos = -1;
  int dof = -1;
};

// Look-ups by what a behaviour needs; ConfigError naming the behaviour if
// the model lacks it.
FreeJoint FindFreeJoint(const mjModel* m, int body, const std::string& behaviour);
int FindActuator(const mjModel* m, const std::string& name, const std::string& behaviour);
int FindBody(const mjModel* m, const std::string& name, const std::string& behaviour);

// Height of the ground (world geoms) below (x, y), or 0 if nothing is hit.
double GroundHeight(const mjModel* m, const mjData* d, double x, double y);

// Planar pose of a free body: position and heading about z; velocities zeroed.
void SetPlanarPose(mjData* d, const FreeJoint& joint, double x, double y, double z,
                   double heading);

// A body's heading: the angle of its x axis in the world's x-y plane.
double Heading(const mjData* d, int body);

}  // namespace bodyschema::sim

#endif  // BODYSCHEMA_SRC_SIM_MODEL_HELPERS_HPP_
