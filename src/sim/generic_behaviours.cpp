// Two behaviours for a user's own robot: a scripted free body and
// sinusoidal actuator commands.
#include <algorithm>
#include <cmath>

#include "sim/behaviour.hpp"
#include "sim/config_error.hpp"
#include "sim/model_helpers.hpp"

namespace bodyschema::sim {
namespace {

// Scripted motion of a free body: the pose is interpolated between keyframes
// (position linearly, orientation by slerp), held after the last one or
// looped. Kinematic: no physics.
class FreeBodyScript final : public Behaviour {
 public:
  FreeBodyScript(const BehaviourConfig& config, const Parameters&, const mjModel* m, int body)
      : keyframes_(config.keyframes), loop_(config.loop) {
    if (keyframes_.empty()) {
      throw ConfigError("'behaviour.keyframes': free-body-script needs keyframes");
    }
    joint_ = FindFreeJoint(m, body, config.type);
  }
  bool kinematic() const override { return true; }
  void Reset(BehaviourContext& c) override { SetPose(c, 0.0); }
  void Control(BehaviourContext& c) override { SetPose(c, c.time + c.step); }

 private:
  static void EulerToQuat(const std::array<double, 3>& degrees, mjtNum q[4]) {
    mjtNum qx[4], qy[4], qz[4], t[4];
    const mjtNum ax[3] = {1, 0, 0}, ay[3] = {0, 1, 0}, az[3] = {0, 0, 1};
    mju_axisAngle2Quat(qx, ax, degrees[0] * kPi / 180);
    mju_axisAngle2Quat(qy, ay, degrees[1] * kPi / 180);
    mju_axisAngle2Quat(qz, az, degrees[2] * kPi / 180);
    mju_mulQuat(t, qy, qx);  // extrinsic x, then y, then z
    mju_mulQuat(q, qz, t);
  }
  void SetPose(BehaviourContext& c, double time) {
    const double end = keyframes_.back().time;
    if (loop_ && end > keyframes_.front().time) {
      time = keyframes_.front().time + std::fmod(time - keyframes_.front().time,
                                                 end - keyframes_.front().time);
    }
    size_t k = 0;
    while (k + 1 < keyframes_.size() && keyframes_[k + 1].time <= time) ++k;
    const Keyframe& a = keyframes_[k];
    const Keyframe& b = keyframes_[std::min(k + 1, keyframes_.size() - 1)];
    const double span = b.time - a.time;
    const double s = span > 0 ? std::clamp((time - a.time) / span, 0.0, 1.0) : 0.0;
    mjtNum* q = c.data->qpos + joint_.qpos;
    for (int i = 0; i < 3; ++i) q[i] = (1 - s) * a.position[i] + s * b.position[i];
    mjtNum qa[4], qb[4];
    EulerToQuat(a.euler, qa);
    EulerToQuat(b.euler, qb);
    // slerp along the shorter arc
    double dot = qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3];
    if (dot < 0) {
      for (mjtNum& v : qb) v = -v;
      dot = -dot;
    }
    double wa = 1 - s, wb = s;
    if (dot < 0.9995) {
      const double theta = std::acos(std::min(1.0, dot));
      wa = std::sin((1 - s) * theta) / std::sin(theta);
      wb = std::sin(s * theta) / std::sin(theta);
    }
    for (int i = 0; i < 4; ++i) q[3 + i] = wa * qa[i] + wb * qb[i];
    mju_normalize4(q + 3);
    for (int i = 0; i < 6; ++i) c.data->qvel[joint_.dof + i] = 0.0;
  }

  std::vector<Keyframe> keyframes_;
  bool loop_;
  FreeJoint joint_;
};

// Sinusoidal commands on every actuator: actuator k gets
// offset + amplitude sin(2 pi frequency t + k phase_step), unless
// `actuators` gives its own; clamped to the actuator's control range.
class SinusoidCommands final : public Behaviour {
 public:
  SinusoidCommands(const BehaviourConfig& config, const Parameters& p, const mjModel* m, int) {
    if (m->nu == 0) throw ConfigError("sinusoid needs a model with actuators");
    for (const auto& [name, s] : config.actuators) {
      if (mj_name2id(m, mjOBJ_ACTUATOR, name.c_str()) < 0) {
        throw ConfigError("'behaviour.actuators." + name + "': no such actuator");
      }
    }
    for (int a = 0; a < m->nu; ++a) {
      const char* name = mj_id2name(m, mjOBJ_ACTUATOR, a);
      Sinusoid s{p["amplitude"], p.NonNegative("frequency"), a * p["phase_step"], p["offset"]};
      if (name && config.actuators.count(name)) s = config.actuators.at(name);
      commands_.push_back(s);
    }
  }
  void Reset(BehaviourContext&) override {}
  void Control(BehaviourContext& c) override {
    for (int a = 0; a < c.model->nu; ++a) {
      const Sinusoid& s = commands_[a];
      double u = s.offset + s.amplitude * std::sin(2 * kPi * s.frequency * c.time + s.phase);
      if (c.model->actuator_ctrllimited[a]) {
        u = std::clamp(u, c.model->actuator_ctrlrange[2 * a], c.model->actuator_ctrlrange[2 * a + 1]);
      }
      c.data->ctrl[a] = u;
    }
  }

 private:
  std::vector<Sinusoid> commands_;
};

}  // namespace

std::vector<BehaviourEntry> GenericBehaviours() {
  return {
      {{"free-body-script",
        "the base body (with a free joint) follows `keyframes`, a list of {\"time\": s, "
        "\"position\": [x, y, z] m, \"euler\": [x, y, z] degrees (extrinsic x-y-z)}, "
        "interpolated linearly (orientation by slerp), held after the last or repeated with "
        "\"loop\": true. Kinematic: physics is not stepped.",
        {}},
       MakeBehaviour<FreeBodyScript>},
      {{"sinusoid",
        "every actuator k gets offset + amplitude sin(2 pi frequency t + k phase_step), "
        "clamped to its control range; \"actuators\": {\"NAME\": {\"amplitude\", "
        "\"frequency\", \"phase\", \"offset\"}} overrides one.",
        {{"amplitude", 0.5, "actuator control units (rad for position servos)"},
         {"frequency", 0.5, "Hz"},
         {"phase_step", 0.7, "rad, phase added per actuator index"},
         {"offset", 0.0, "actuator control units"}}},
       MakeBehaviour<SinusoidCommands>},
  };
}

}  // namespace bodyschema::sim
