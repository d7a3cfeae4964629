// The built-in behaviours: the paper's four Khepera conditions, the quadruped
// walk, and two generic ones for a user's own robot.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <set>

#include "bodyschema/io.hpp"
#include "sim/behaviour.hpp"

namespace bodyschema::sim {
namespace {

constexpr double kPi = std::numbers::pi;

double WrapAngle(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

// Numeric parameters with defaults; unknown names are an error.
class Parameters {
 public:
  Parameters(const BehaviourConfig& config, const std::string& file,
             std::initializer_list<std::pair<const char*, double>> defaults)
      : file_(file), type_(config.type) {
    for (const auto& [name, value] : defaults) values_[name] = value;
    for (const auto& [name, value] : config.parameters) {
      if (!values_.count(name)) Fail(name, "unknown parameter for " + config.type);
      values_[name] = value;
    }
  }
  double operator[](const std::string& name) const { return values_.at(name); }
  double Positive(const std::string& name) const {
    if (!(values_.at(name) > 0.0)) Fail(name, "must be > 0");
    return values_.at(name);
  }
  double NonNegative(const std::string& name) const {
    if (!(values_.at(name) >= 0.0)) Fail(name, "must be >= 0");
    return values_.at(name);
  }
  [[noreturn]] void Fail(const std::string& name, const std::string& message) const {
    throw InputError(file_, 0, 0, "'behaviour." + name + "': " + message);
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_, type_;
  std::map<std::string, double> values_;
};

// The free joint of a body: where its pose lives in qpos and qvel.
struct FreeJoint {
  int qpos = -1;
  int dof = -1;
};

FreeJoint FindFreeJoint(const mjModel* m, int body, const std::string& file,
                        const std::string& behaviour) {
  for (int j = m->body_jntadr[body]; j >= 0 && j < m->body_jntadr[body] + m->body_jntnum[body];
       ++j) {
    if (m->jnt_type[j] == mjJNT_FREE) return {m->jnt_qposadr[j], m->jnt_dofadr[j]};
  }
  throw InputError(file, 0, 0,
                   behaviour + " needs body '" + std::string(mj_id2name(m, mjOBJ_BODY, body)) +
                       "' to have a free joint");
}

int FindActuator(const mjModel* m, const std::string& name, const std::string& file,
                 const std::string& behaviour) {
  const int id = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
  if (id < 0) throw InputError(file, 0, 0, behaviour + " needs an actuator named '" + name + "'");
  return id;
}

int FindBody(const mjModel* m, const std::string& name, const std::string& file,
             const std::string& behaviour) {
  const int id = mj_name2id(m, mjOBJ_BODY, name.c_str());
  if (id < 0) throw InputError(file, 0, 0, behaviour + " needs a body named '" + name + "'");
  return id;
}

// Height of the ground (world geoms) below (x, y), or 0 if nothing is hit.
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

// Planar pose of a free body: position on the ground plane and heading.
void SetPlanarPose(const mjModel* m, mjData* d, const FreeJoint& joint, double x, double y,
                   double z, double heading) {
  mjtNum* q = d->qpos + joint.qpos;
  q[0] = x;
  q[1] = y;
  q[2] = z;
  q[3] = std::cos(heading / 2);
  q[4] = 0.0;
  q[5] = 0.0;
  q[6] = std::sin(heading / 2);
  for (int k = 0; k < 6; ++k) d->qvel[joint.dof + k] = 0.0;
  (void)m;
}

double Heading(const mjData* d, int body) {
  const mjtNum* r = d->xmat + 9 * body;
  return std::atan2(r[3], r[0]);
}

// A differential drive: actuators <body>_wheel_left / _right, wheel angular
// velocity servos. Wheels 53 mm apart, radius 7.5 mm (models/khepera.xml).
class WheelDrive {
 public:
  static constexpr double kWheelBase = 0.053, kWheelRadius = 0.0075;
  WheelDrive(const mjModel* m, const std::string& body, const std::string& file,
             const std::string& behaviour)
      : left_(FindActuator(m, body + "_wheel_left", file, behaviour)),
        right_(FindActuator(m, body + "_wheel_right", file, behaviour)) {}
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
  KheperaBody(const mjModel* m, int body_id, const std::string& file, const std::string& behaviour)
      : body(body_id),
        joint(FindFreeJoint(m, body_id, file, behaviour)),
        drive(m, mj_id2name(m, mjOBJ_BODY, body_id), file, behaviour) {}
  void Place(const mjModel* m, mjData* d, double x, double y, double heading) const {
    SetPlanarPose(m, d, joint, x, y, m->qpos0[joint.qpos + 2], heading);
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

#define BODYSCHEMA_WANDER_DEFAULTS                                                          \
  {"speed_min", 0.02}, {"speed_max", 0.08}, {"turn_rate_max", 0.8}, {"interval_min", 1.0}, \
      {"interval_max", 5.0}, {"wall_margin", 0.1}, {"arena_half", 0.5}

// (a) rotation in place at a random spot off the centre (under the light
// every heading looks the same).
class KheperaRotate final : public Behaviour {
 public:
  KheperaRotate(const BehaviourConfig& config, const mjModel* m, int body, const std::string& file)
      : robot_(m, body, file, config.type) {
    const Parameters p(config, file,
                       {{"turn_period", 13.44}, {"direction", 1.0}, {"start_radius_min", 0.25},
                        {"start_radius_max", 0.4}});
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

// (b) random motion.
class KheperaRandom final : public Behaviour {
 public:
  KheperaRandom(const BehaviourConfig& config, const mjModel* m, int body, const std::string& file)
      : robot_(m, body, file, config.type) {
    const Parameters p(config, file, {BODYSCHEMA_WANDER_DEFAULTS});
    wander_ = RandomWander(p);
  }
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
  KheperaAvoid(const BehaviourConfig& config, const mjModel* m, int body, const std::string& file)
      : robot_(m, body, file, config.type) {
    const Parameters p(config, file,
                       {{"speed", 0.06}, {"proximity_range", 0.06}, {"turn_gain", 4.0},
                        {"wander", 0.4}, {"arena_half", 0.5}});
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
      throw InputError(file, 0, 0, config.type + " needs light sites on the robot's body");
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
  KheperaFollow(const BehaviourConfig& config, const mjModel* m, int body, const std::string& file)
      : robot_(m, body, file, config.type),
        leader_(m, FindBody(m, "leader", file, config.type), file, config.type) {
    const Parameters p(config, file,
                       {BODYSCHEMA_WANDER_DEFAULTS, {"follow_distance", 0.12}, {"follow_gain", 1.5},
                        {"follow_turn_gain", 3.0}, {"follow_speed_max", 0.12}});
    wander_ = RandomWander(p);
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

// (d) a trot (see Posture). It turns
// towards the centre when it gets near the terrain's edge, and to a random
// new heading now and then. Meanwhile the head looks around (see ScanHead).
class QuadrupedWalk final : public Behaviour {
 public:
  QuadrupedWalk(const BehaviourConfig& config, const mjModel* m, int body, const std::string& file)
      : body_(body) {
    const Parameters p(config, file,
                       {{"frequency", 0.8}, {"hip_amplitude", 0.25}, {"knee_bend", 0.7},
                        {"knee_lift", 0.5}, {"hip_splay", 0.06}, {"turn_roll", 0.3}, {"turn_slowdown", 0.7}, {"turn_gain", 0.8},
                        {"turn_max", 0.25}, {"edge_radius", 0.4}, {"wander_interval", 15.0},
                        {"neck_nod", 0.0}, {"neck_tilt_min", -0.3}, {"neck_tilt_max", 1.4},
                        {"head_pan_max", 1.5}, {"head_tilt_min", -1.5}, {"head_tilt_max", 0.8},
                        {"head_scan_speed", 1.8}, {"ramp", 1.0}});
    frequency_ = p.Positive("frequency");
    hip_amplitude_ = p.NonNegative("hip_amplitude");
    knee_bend_ = p.NonNegative("knee_bend");
    knee_lift_ = p.NonNegative("knee_lift");
    hip_splay_ = p["hip_splay"];
    turn_roll_ = p.NonNegative("turn_roll");
    turn_slowdown_ = p.NonNegative("turn_slowdown");
    if (turn_slowdown_ > 1.0) p.Fail("turn_slowdown", "must be <= 1");
    turn_gain_ = p.NonNegative("turn_gain");
    turn_max_ = p.NonNegative("turn_max");
    edge_radius_ = p.Positive("edge_radius");
    wander_interval_ = p.Positive("wander_interval");
    neck_nod_ = p["neck_nod"];
    head_low_ = {p["neck_tilt_min"], -p.NonNegative("head_pan_max"), p["head_tilt_min"]};
    head_high_ = {p["neck_tilt_max"], p["head_pan_max"], p["head_tilt_max"]};
    if (head_low_[0] > head_high_[0]) p.Fail("neck_tilt_max", "must be >= neck_tilt_min");
    if (head_low_[2] > head_high_[2]) p.Fail("head_tilt_max", "must be >= head_tilt_min");
    head_scan_speed_ = p.Positive("head_scan_speed");
    ramp_ = p.Positive("ramp");
    joint_ = FindFreeJoint(m, body, file, config.type);
    for (int leg = 0; leg < 4; ++leg) {
      const std::string prefix = kLegs[leg];
      roll_[leg] = FindActuator(m, prefix + "_hip_roll", file, config.type);
      pitch_[leg] = FindActuator(m, prefix + "_hip_pitch", file, config.type);
      knee_[leg] = FindActuator(m, prefix + "_knee", file, config.type);
    }
    neck_ = FindActuator(m, "neck_tilt", file, config.type);
    pan_ = FindActuator(m, "head_pan", file, config.type);
    tilt_ = FindActuator(m, "head_tilt", file, config.type);
  }

  void Reset(BehaviourContext& c) override {
    // stand above the ground at the centre, legs in the stance posture
    const double ground = GroundHeight(c.model, c.data, 0.0, 0.0);
    const double leg = 0.065 * 2 * std::cos(knee_bend_ / 2) + 0.013 + 0.02;
    SetPlanarPose(c.model, c.data, joint_, 0.0, 0.0, ground + leg + 0.005,
                  c.random->Uniform(0, 2 * kPi));
    target_heading_ = Heading(c.data, body_);
    Posture(c, 0.0, 0.0, 0.0);
    for (int a = 0; a < c.model->nu; ++a) {
      const int joint = c.model->actuator_trnid[2 * a];
      if (c.model->actuator_trntype[a] == mjTRN_JOINT && joint >= 0) {
        c.data->qpos[c.model->jnt_qposadr[joint]] = c.data->ctrl[a];
      }
    }
    next_wander_ = wander_interval_;
    for (int k = 0; k < 3; ++k) head_[k] = (head_low_[k] + head_high_[k]) / 2;
    DrawHeadTarget(c);
  }

  void Control(BehaviourContext& c) override {
    const mjtNum* p = c.data->xpos + 3 * body_;
    const double heading = Heading(c.data, body_);
    if (std::hypot(p[0], p[1]) > edge_radius_) {
      target_heading_ = std::atan2(-p[1], -p[0]);
    } else if (c.time >= next_wander_) {
      target_heading_ = heading + c.random->Uniform(-kPi / 2, kPi / 2);
      next_wander_ = c.time + wander_interval_ * c.random->Uniform(0.5, 1.5);
    }
    const double turn =
        std::clamp(turn_gain_ * WrapAngle(target_heading_ - heading), -turn_max_, turn_max_);
    const double ramp = std::min(1.0, c.time / ramp_);
    if (ramp >= 1.0) ScanHead(c);
    Posture(c, 2 * kPi * frequency_ * c.time, ramp, turn);
  }

 private:
  static constexpr const char* kLegs[4] = {"fl", "fr", "rl", "rr"};

  // The next sweep: one head joint, chosen at random, goes to the far end of
  // its range; the others hold.
  void DrawHeadTarget(BehaviourContext& c) {
    head_joint_ = std::min(2, static_cast<int>(c.random->Uniform(0.0, 3.0)));
    const int k = head_joint_;
    head_target_ = head_[k] - head_low_[k] > head_high_[k] - head_[k] ? head_low_[k] : head_high_[k];
  }

  // The head looks around in sweeps of one joint at a time at a constant
  // head_scan_speed. One joint turning at a constant rate turns the head about
  // a fixed axis (in the head's frame), so every sensor sees the same change
  // delayed by its angle about that axis: a TDOA, as rotation in place gives
  // the Khepera. Several joints at once, or a sinusoid repeating within T,
  // would blur the lags.
  void ScanHead(BehaviourContext& c) {
    const int k = head_joint_;
    const double move = head_scan_speed_ * c.step;
    if (std::abs(head_target_ - head_[k]) <= move) {
      head_[k] = head_target_;
      DrawHeadTarget(c);
      return;
    }
    head_[k] += head_target_ > head_[k] ? move : -move;
  }

  // A trot: diagonal legs (front left with rear right, front right with rear
  // left) in phase, half a cycle apart. Hip pitch > 0 swings a leg backwards
  // (rotation about +y); a knee angle k needs hip offset -k/2 to keep the foot
  // under the hip; knees lift the legs while they swing forward. Turning
  // (turn > 0 = left): left strides shorten, right ones lengthen (and both
  // shorten by turn_slowdown at the largest turn), and in
  // stance the front feet sweep right and the rear feet left (hip roll > 0
  // moves a foot to the left), which yaws the body.
  void Posture(BehaviourContext& c, double phase, double ramp, double turn) {
    // shorter strides on both sides while turning hard, for a tight circle
    const double forward =
        1.0 - (turn_max_ > 0.0 ? turn_slowdown_ * std::abs(turn) / turn_max_ : 0.0);
    for (int leg = 0; leg < 4; ++leg) {
      const bool front = leg < 2, left = leg % 2 == 0;
      const double leg_phase = phase + ((leg == 0 || leg == 3) ? 0.0 : kPi);
      // stride position: -1 = foot forward, +1 = foot back; stance while it grows
      const double stride = -std::cos(leg_phase);
      const double lift = std::max(0.0, -std::sin(leg_phase));
      const double amplitude = ramp * hip_amplitude_ * (forward + (left ? -turn : turn));
      const double knee = (front ? -1.0 : 1.0) * (knee_bend_ + ramp * knee_lift_ * lift);
      const double hip_offset = -(front ? -1.0 : 1.0) * knee_bend_ / 2;
      c.data->ctrl[pitch_[leg]] = hip_offset + amplitude * stride;
      c.data->ctrl[knee_[leg]] = knee;
      c.data->ctrl[roll_[leg]] = (left ? hip_splay_ : -hip_splay_) -
                                 (front ? 1.0 : -1.0) * ramp * turn_roll_ * turn * stride;
    }
    c.data->ctrl[neck_] = head_[0] + ramp * neck_nod_ * std::sin(2 * phase);
    c.data->ctrl[pan_] = head_[1];
    c.data->ctrl[tilt_] = head_[2];
  }

  int body_;
  FreeJoint joint_;
  int roll_[4], pitch_[4], knee_[4], neck_, pan_, tilt_;
  double frequency_, hip_amplitude_, knee_bend_, knee_lift_, hip_splay_, turn_roll_,
      turn_slowdown_, turn_gain_,
      turn_max_,
      edge_radius_, wander_interval_, neck_nod_, head_scan_speed_, ramp_;
  double target_heading_ = 0.0, next_wander_ = 0.0;
  // head joints (neck tilt, pan, head tilt), rad: their scan ranges and the
  // commanded positions
  std::array<double, 3> head_low_{}, head_high_{}, head_{};
  int head_joint_ = 1;        // the joint sweeping now
  double head_target_ = 0.0;  // where it stops, rad
};

// Scripted motion of a free body: the pose is interpolated between keyframes
// (position linearly, orientation by slerp), held after the last one or
// looped. Kinematic: no physics.
class FreeBodyScript final : public Behaviour {
 public:
  FreeBodyScript(const BehaviourConfig& config, const mjModel* m, int body, const std::string& file)
      : keyframes_(config.keyframes), loop_(config.loop) {
    const Parameters p(config, file, {});
    if (keyframes_.empty()) {
      throw InputError(file, 0, 0, "'behaviour.keyframes': free-body-script needs keyframes");
    }
    joint_ = FindFreeJoint(m, body, file, config.type);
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
  SinusoidCommands(const BehaviourConfig& config, const mjModel* m, const std::string& file) {
    const Parameters p(config, file,
                       {{"amplitude", 0.5}, {"frequency", 0.5}, {"phase_step", 0.7},
                        {"offset", 0.0}});
    if (m->nu == 0) throw InputError(file, 0, 0, "sinusoid needs a model with actuators");
    for (const auto& [name, s] : config.actuators) {
      if (mj_name2id(m, mjOBJ_ACTUATOR, name.c_str()) < 0) {
        throw InputError(file, 0, 0, "'behaviour.actuators." + name + "': no such actuator");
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

std::unique_ptr<Behaviour> CreateBehaviour(const BehaviourConfig& config, const mjModel* model,
                                           int base_body, const std::string& file) {
  const std::string& t = config.type;
  if (t == "khepera-rotate") return std::make_unique<KheperaRotate>(config, model, base_body, file);
  if (t == "khepera-random") return std::make_unique<KheperaRandom>(config, model, base_body, file);
  if (t == "khepera-avoid") return std::make_unique<KheperaAvoid>(config, model, base_body, file);
  if (t == "khepera-follow") return std::make_unique<KheperaFollow>(config, model, base_body, file);
  if (t == "quadruped-walk") return std::make_unique<QuadrupedWalk>(config, model, base_body, file);
  if (t == "free-body-script") {
    return std::make_unique<FreeBodyScript>(config, model, base_body, file);
  }
  if (t == "sinusoid") return std::make_unique<SinusoidCommands>(config, model, file);
  throw InputError(file, 0, 0, "'behaviour.type': unknown behaviour '" + t + "'");
}

}  // namespace bodyschema::sim
