#include "sim/model_helpers.hpp"

#include <cmath>

#include "sim/config_error.hpp"

namespace bodyschema::sim {

double WrapAngle(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

FreeJoint FindFreeJoint(const mjModel* m, int body, const std::string& behaviour) {
  for (int j = m->body_jntadr[body]; j >= 0 && j < m->body_jntadr[body] + m->body_jntnum[body];
       ++j) {
    if (m->jnt_type[j] == mjJNT_FREE) return {m->jnt_qposadr[j], m->jnt_dofadr[j]};
  }
  throw ConfigError(behaviour + " needs body '" + std::string(mj_id2name(m, mjOBJ_BODY, body)) +
                    "' to have a free joint");
}

int FindActuator(const mjModel* m, const std::string& name, const std::string& behaviour) {
  const int id = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
  if (id < 0) throw ConfigError(behaviour + " needs an actuator named '" + name + "'");
  return id;
}

int FindBody(const mjModel* m, const std::string& name, const std::string& behaviour) {
  const int id = mj_name2id(m, mjOBJ_BODY, name.c_str());
  if (id < 0) throw ConfigError(behaviour + " needs a body named '" + name + "'");
  return id;
}

double GroundHeight(const mjModel* m, const mjData* d, double x, double y) {
  const mjtNum start[3] = {x, y, 5.0}, down[3] = {0.0, 0.0, -10.0};
  int geom = -1;
  // geom group 0 only: robots keep their geoms in other groups (planes and
  // height fields ignore the groups and always count)
  const mjtByte groups[mjNGROUP] = {1, 0, 0, 0, 0, 0};
  const mjtNum hit = mj_ray(m, d, start, down, groups, 1, -1, &geom);
  if (hit < 0 || geom < 0 || m->geom_bodyid[geom] != 0) return 0.0;
  return 5.0 - 10.0 * hit;
}

void SetPlanarPose(mjData* d, const FreeJoint& joint, double x, double y, double z,
                   double heading) {
  mjtNum* q = d->qpos + joint.qpos;
  q[0] = x;
  q[1] = y;
  q[2] = z;
  q[3] = std::cos(heading / 2);
  q[4] = 0.0;
  q[5] = 0.0;
  q[6] = std::sin(heading / 2);
  for (int k = 0; k < 6; ++k) d->qvel[joint.dof + k] = 0.0;
}

double Heading(const mjData* d, int body) {
  const mjtNum* r = d->xmat + 9 * body;
  return std::atan2(r[3], r[0]);
}

}  // namespace bodyschema::sim
