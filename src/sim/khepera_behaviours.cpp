// The paper's Khepera conditions: (a) rotation, (b) random motion, (c)
// obstacle avoidance, and the abstract's robot that follows another.
#include <algorithm>
#include <array>
#include <cmath>

#include "sim/behaviour.hpp"
#include "sim/config_error.hpp"
#include "sim/model_helpers.hpp"

namespace bodyschema::sim {
namespace {

// A differential drive: actuators <body>_wheel_left / _right, wheel angular
// velocity servos. Wheels 53 mm apart, radius 7.5 mm (models/khepera.xml).
class WheelDrive {
 public:
  static constexpr double kWheelBase = 0.053, kWheelRadius = 0.0075;
  WheelDrive(const mjModel* m, const std::string& body, const std::string& behaviour)
      : left_(FindActuator(m, body + "_wheel_left", behaviour)),
        right_(FindActuator(m, body + "_wheel_right", behaviour)) {}
  // forward speed (m/s) and turn rate (rad/s, positive to the left)
  void Set(mjData* d, double speed, double turn_rate) const {
    d->ctrl[left_] = (speed - turn_rate * kWheelBase / 2) / kWheelRadius;
    d->ctrl[right_] = (speed + turn_rate * kWheelBase / 2) / kWheelRadius;
  }

 private:
  int left_ = -1, right_ = -1;
};

// A Khepera-like robot to drive: its free joint and its wheels.
struct KheperaBody {
  KheperaBody(const mjModel* m, int body_id, const std::string& behaviour)
      : body(body_id),
        joint(FindFreeJoint(m, body_id, behaviour)),
        drive(m, mj_id2name(m, mjOBJ_BODY, body_id), behaviour) {}
  void Place(const mjModel* m, mjData* d, double x, double y, double heading) const {
    SetPlanarPose(d, joint, x, y, m->qpos0[joint.qpos + 2], heading);
  }
  int body;
  FreeJoint joint;
  WheelDrive drive;
};

// Random wandering inside a square arena: forward speed and turn rate redrawn
// at random intervals; near a wall and heading out, it turns in place towards
// the centre first. Shared by khepera-random and the leader of khepera-follow.
class RandomWander {
 public:
  RandomWander() = default;
  explicit RandomWander(const Parameters& p)
      : speed_min_(p.NonNegative("speed_min")),
        speed_max_(p.Positive("speed_max")),
        turn_rate_max_(p.NonNegative("turn_rate_max")),
        interval_min_(p.Positive("interval_min")),
        interval_max_(p.Positive("interval_max")),
        wall_margin_(p.NonNegative("wall_margin")),
        arena_half_(p.Positive("arena_half")) {
    if (speed_min_ > speed_max_) p.Fail("speed_min", "must be <= speed_max");
    if (interval_min_ > interval_max_) p.Fail("interval_min", "must be <= interval_max");
  }
  void Control(BehaviourContext& c, int body, const WheelDrive& drive) {
    if (c.time >= next_change_) {
      speed_ = c.random->Uniform(speed_min_, speed_max_);
      turn_rate_ = c.random->Uniform(-turn_rate_max_, turn_rate_max_);
      next_change_ = c.time + c.random->Uniform(interval_min_, interval_max_);
    }
    const mjtNum* p = c.data->xpos + 3 * body;
    const double limit = arena_half_ - wall_margin_;
    double speed = speed_, turn_rate = turn_rate_;
    if (std::abs(p[0]) > limit || std::abs(p[1]) > limit) {
      const double error = WrapAngle(std::atan2(-p[1], -p[0]) - Heading(c.data, body));
      if (std::abs(error) > kPi / 3) {
        speed = 0.0;
        turn_rate = (error > 0 ? 1.0 : -1.0) * std::max(1.0, turn_rate_max_);
      }
    }
    drive.Set(c.data, speed, turn_rate);
  }

 private:
  double speed_min_ = 0, speed_max_ = 0, turn_rate_max_ = 0, interval_min_ = 1,
         interval_max_ = 1, wall_margin_ = 0, arena_half_ = 0.5;
  double speed_ = 0, turn_rate_ = 0, next_change_ = 0;
};

// khepera-rotate's, shared by khepera-turret.
std::vector<BehaviourParameterInfo> RotateParameters(const std::string& turn_period_meaning) {
  return {{"turn_period", 13.44, turn_period_meaning},
          {"direction", 1.0, "1 = counter-clockwise, -1 = clockwise"},
          {"start_radius_min", 0.25, "m, nearest start to the arena's centre"},
          {"start_radius_max", 0.4, "m, farthest start from the arena's centre"}};
}

std::vector<BehaviourParameterInfo> WanderParameters() {
  return {{"speed_min", 0.02, "m/s, slowest forward speed drawn"},
          {"speed_max", 0.08, "m/s, fastest forward speed drawn"},
          {"turn_rate_max", 0.8, "rad/s, largest turn rate drawn (either way)"},
          {"interval_min", 1.0, "s, shortest time before the next draw"},
          {"interval_max", 5.0, "s, longest time before the next draw"},
          {"wall_margin", 0.1, "m, distance from a wall where it turns back to the centre"},
          {"arena_half", 0.5, "m, half the arena's side"}};
}

// (a) rotation in place at a random spot off the centre (under the light
// every heading looks the same).
class KheperaRotate final : public Behaviour {
 public:
  KheperaRotate(const BehaviourConfig& config, const Parameters& p, const mjModel* m, int body)
      : robot_(m, body, config.type) {
    if (p["direction"] != 1.0 && p["direction"] != -1.0) p.Fail("direction", "must be 1 or -1");
    turn_rate_ = 2 * kPi / p.Positive("turn_period") * (p["direction"] < 0 ? -1.0 : 1.0);
    radius_min_ = p.NonNegative("start_radius_min");
    radius_max_ = p.Positive("start_radius_max");
    if (radius_min_ > radius_max_) p.Fail("start_radius_min", "must be <= start_radius_max");
  }
  void Reset(BehaviourContext& c) override {
    const double r = c.random->Uniform(radius_min_, radius_max_);
    const double a = c.random->Uniform(0, 2 * kPi);
    robot_.Place(c.model, c.data, r * std::cos(a), r * std::sin(a), c.random->Uniform(0, 2 * kPi));
  }
  void Control(BehaviourContext& c) override { robot_.drive.Set(c.data, 0.0, turn_rate_); }

 private:
  KheperaBody robot_;
  double turn_rate_, radius_min_, radius_max_;
};

// A two-part body: rotation in place as (a), while the turret turns relative
// to the chassis at a steady rate and scans back and forth on top of it.
class KheperaTurret final : public Behaviour {
 public:
  KheperaTurret(const BehaviourConfig& config, const Parameters& p, const mjModel* m, int body)
      : rotate_(config, p, m, body),
        turret_(FindActuator(m, std::string(mj_id2name(m, mjOBJ_BODY, body)) + "_head_turn",
                             config.type)),
        turret_rate_(p["turret_rate"]),
        scan_(p.NonNegative("turret_scan")),
        scan_period_(p.Positive("turret_scan_period")) {}
  void Reset(BehaviourContext& c) override { rotate_.Reset(c); }
  void Control(BehaviourContext& c) override {
    rotate_.Control(c);
    c.data->ctrl[turret_] =
        turret_rate_ * c.time + scan_ * std::sin(2 * kPi * c.time / scan_period_);
  }

 private:
  KheperaRotate rotate_;
  int turret_;
  double turret_rate_, scan_, scan_period_;
};

// (b) random motion.
class KheperaRandom final : public Behaviour {
 public:
  KheperaRandom(const BehaviourConfig& config, const Parameters& p, const mjModel* m, int body)
      : robot_(m, body, config.type), wander_(p) {}
  void Reset(BehaviourContext& c) override {
    // one draw per statement: argument evaluation order is unspecified
    const double x = c.random->Uniform(-0.3, 0.3), y = c.random->Uniform(-0.3, 0.3);
    const double heading = c.random->Uniform(0, 2 * kPi);
    robot_.Place(c.model, c.data, x, y, heading);
  }
  void Control(BehaviourContext& c) override { wander_.Control(c, robot_.body, robot_.drive); }

 private:
  KheperaBody robot_;
  RandomWander wander_;
};

// (c) obstacle avoidance, Braitenberg style, driven by proximity sensors: a
// horizontal ray along each light sensor's normal (the Khepera's IR sensors
// share their housings), reading 1 - distance / range within range.
class KheperaAvoid final : public Behaviour {
 public:
  KheperaAvoid(const BehaviourConfig& config, const Parameters& p, const mjModel* m, int body)
      : robot_(m, body, config.type) {
    speed_ = p.Positive("speed");
    range_ = p.Positive("proximity_range");
    turn_gain_ = p.NonNegative("turn_gain");
    wander_sigma_ = p.NonNegative("wander");
    arena_half_ = p.Positive("arena_half");
    for (int s = 0; s < m->nsite; ++s) {
      const char* name = mj_id2name(m, mjOBJ_SITE, s);
      if (name && std::string(name).rfind("light", 0) == 0 && m->site_bodyid[s] == body) {
        proximity_sites_.push_back(s);
      }
    }
    if (proximity_sites_.empty()) {
      throw ConfigError(config.type + " needs light sites on the robot's body");
    }
  }
  void Reset(BehaviourContext& c) override {
    // a free spot: away from every obstacle (checked with the proximity rays
    // after placing), tried in a deterministic random order
    for (int attempt = 0; attempt < 200; ++attempt) {
      const double x = c.random->Uniform(-0.4, 0.4), y = c.random->Uniform(-0.4, 0.4);
      const double heading = c.random->Uniform(0, 2 * kPi);
      robot_.Place(c.model, c.data, x, y, heading);
      mj_kinematics(c.model, c.data);
      if (Clear(c)) break;
    }
    last_position_ = {c.data->qpos[robot_.joint.qpos], c.data->qpos[robot_.joint.qpos + 1]};
  }
  void Control(BehaviourContext& c) override {
    // slowly varying wander (Ornstein-Uhlenbeck, 2 s time constant)
    const double tau = 2.0;
    wander_ += -wander_ / tau * c.step +
               wander_sigma_ * std::sqrt(2 * c.step / tau) * c.random->Normal();
    double turn = wander_, front = 0.0;
    for (int s : proximity_sites_) {
      const double activation = Proximity(c, s);
      const double angle = SiteAngle(c, s);
      if (std::cos(angle) > 0.0) turn -= turn_gain_ * activation * (std::sin(angle) >= 0 ? 1 : -1);
      if (std::cos(angle) > std::cos(kPi / 5)) front = std::max(front, activation);
    }
    double speed = speed_ * std::max(0.0, 1.0 - 1.5 * front);
    if (front > 0.7) speed = -0.3 * speed_;
    // unstick: if it has hardly moved for 4 s, spin for a while
    const double x = c.data->qpos[robot_.joint.qpos], y = c.data->qpos[robot_.joint.qpos + 1];
    if (c.time >= next_stuck_check_) {
      if (std::hypot(x - last_position_[0], y - last_position_[1]) < 0.01) {
        spin_until_ = c.time + 1.5;
        spin_direction_ = c.random->Uniform() < 0.5 ? -1.0 : 1.0;
      }
      last_position_ = {x, y};
      next_stuck_check_ = c.time + 4.0;
    }
    if (c.time < spin_until_) {
      speed = 0.0;
      turn = 2.0 * spin_direction_;
    }
    robot_.drive.Set(c.data, speed, std::clamp(turn, -3.0, 3.0));
  }

 private:
  // the site's horizontal pointing angle in the body frame
  double SiteAngle(const BehaviourContext& c, int site) const {
    const mjtNum* r = c.model->site_quat + 4 * site;
    mjtNum mat[9];
    mju_quat2Mat(mat, r);
    return std::atan2(mat[5], mat[2]);
  }
  double Proximity(const BehaviourContext& c, int site) const {
    const mjtNum* p = c.data->site_xpos + 3 * site;
    const mjtNum* r = c.data->site_xmat + 9 * site;
    double nx = r[2], ny = r[5];
    const double len = std::hypot(nx, ny);
    if (len < 1e-9) return 0.0;
    const mjtNum vec[3] = {nx / len * range_, ny / len * range_, 0.0};
    int geom = -1;
    const mjtNum hit = mj_ray(c.model, c.data, p, vec, nullptr, 1, robot_.body, &geom);
    if (hit < 0 || hit > 1) return 0.0;
    return 1.0 - hit;
  }
  // nothing within proximity range of any sensor
  bool Clear(const BehaviourContext& c) const {
    for (int s : proximity_sites_) {
      if (Proximity(c, s) > 0.0) return false;
    }
    return true;
  }

  KheperaBody robot_;
  std::vector<int> proximity_sites_;
  double speed_, range_, turn_gain_, wander_sigma_, arena_half_;
  double wander_ = 0.0, next_stuck_check_ = 4.0, spin_until_ = -1.0, spin_direction_ = 1.0;
  std::array<double, 2> last_position_{};
};

// The follower of khepera-follow: a second robot, body "leader", wanders at
// random; the robot with the sensors keeps `follow_distance` behind it. The
// follower steers on the leader's true position (its light sensors feed only
// the body schema).
class KheperaFollow final : public Behaviour {
 public:
  KheperaFollow(const BehaviourConfig& config, const Parameters& p, const mjModel* m, int body)
      : robot_(m, body, config.type),
        leader_(m, FindBody(m, "leader", config.type), config.type),
        wander_(p) {
    distance_ = p.Positive("follow_distance");
    gain_ = p.Positive("follow_gain");
    turn_gain_ = p.Positive("follow_turn_gain");
    speed_max_ = p.Positive("follow_speed_max");
  }
  void Reset(BehaviourContext& c) override {
    const double x = c.random->Uniform(-0.25, 0.25), y = c.random->Uniform(-0.25, 0.25);
    const double heading = c.random->Uniform(0, 2 * kPi);
    leader_.Place(c.model, c.data, x, y, heading);
    robot_.Place(c.model, c.data, x - 0.15 * std::cos(heading), y - 0.15 * std::sin(heading),
                 heading);
  }
  void Control(BehaviourContext& c) override {
    wander_.Control(c, leader_.body, leader_.drive);
    const mjtNum* me = c.data->xpos + 3 * robot_.body;
    const mjtNum* leader = c.data->xpos + 3 * leader_.body;
    const double dx = leader[0] - me[0], dy = leader[1] - me[1];
    const double error = WrapAngle(std::atan2(dy, dx) - Heading(c.data, robot_.body));
    const double speed = std::clamp(gain_ * (std::hypot(dx, dy) - distance_), 0.0, speed_max_) *
                         std::max(0.0, std::cos(error));
    robot_.drive.Set(c.data, speed, std::clamp(turn_gain_ * error, -3.0, 3.0));
  }

 private:
  KheperaBody robot_, leader_;
  RandomWander wander_;
  double distance_, gain_, turn_gain_, speed_max_;
};

}  // namespace

std::vector<BehaviourEntry> KheperaBehaviours() {
  const std::string wheels =
      "Needs a base body with a free joint and actuators `<body>_wheel_left` / `_right` (wheel "
      "angular velocity, rad/s).";
  std::vector<BehaviourParameterInfo> follow = WanderParameters();
  for (auto& p : follow) p.meaning = "the leader's " + p.meaning;
  follow.insert(follow.end(),
                {{"follow_distance", 0.12, "m, how far behind the leader the follower keeps"},
                 {"follow_gain", 1.5, "1/s, forward speed per metre of distance error"},
                 {"follow_turn_gain", 3.0, "1/s, turn rate per radian of heading error"},
                 {"follow_speed_max", 0.12, "m/s, the follower's top speed"}});
  std::vector<BehaviourParameterInfo> turret =
      RotateParameters("s, commanded time of one full turn of the chassis");
  turret.insert(turret.end(),
                {{"turret_rate", 0.3, "rad/s, the turret's steady turn relative to the chassis"},
                 {"turret_scan", 0.0, "rad, amplitude of the turret's scan back and forth"},
                 {"turret_scan_period", 20.0, "s, period of the scan"}});
  return {
      {{"khepera-rotate",
        "(a) rotation in place at a random spot off the centre. " + wheels,
        RotateParameters("s, commanded time of one full turn")},
       MakeBehaviour<KheperaRotate>},
      {{"khepera-turret",
        "a two-part body: rotation in place as khepera-rotate, while the turret (a hinge about "
        "the chassis' z axis with a position servo `<body>_head_turn`, rad) turns relative to "
        "the chassis at turret_rate and scans by +-turret_scan on top of that. " + wheels,
        turret},
       MakeBehaviour<KheperaTurret>},
      {{"khepera-random",
        "(b) random motion: forward speed and turn rate redrawn at random intervals; near a "
        "wall and heading out, it first turns in place towards the centre. " + wheels,
        WanderParameters()},
       MakeBehaviour<KheperaRandom>},
      {{"khepera-avoid",
        "(c) Braitenberg obstacle avoidance from proximity rays along the base body's light "
        "sites, plus a slow random wander; spins free when stuck. " + wheels,
        {{"speed", 0.06, "m/s, forward speed with nothing ahead"},
         {"proximity_range", 0.06, "m, range of each proximity ray"},
         {"turn_gain", 4.0, "rad/s, turn rate per unit of proximity reading"},
         {"wander", 0.4, "rad/s, strength of the random wander"},
         {"arena_half", 0.5, "m, half the arena's side"}}},
       MakeBehaviour<KheperaAvoid>},
      {{"khepera-follow",
        "the abstract's robot that follows another: a body `leader` (with actuators "
        "`leader_wheel_left` / `_right`) wanders like khepera-random, and the robot follows it, "
        "steering on the leader's true position. " + wheels,
        follow},
       MakeBehaviour<KheperaFollow>},
  };
}

}  // namespace bodyschema::sim
