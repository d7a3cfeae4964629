// (d) the quadruped's walk, with a head that looks around.
#include <algorithm>
#include <array>
#include <cmath>

#include "sim/behaviour.hpp"
#include "sim/model_helpers.hpp"

namespace bodyschema::sim {
namespace {

// (d) a trot (see Posture). It turns
// towards the centre when it gets near the terrain's edge, and to a random
// new heading now and then. Meanwhile the head looks around (see ScanHead).
class QuadrupedWalk final : public Behaviour {
 public:
  QuadrupedWalk(const BehaviourConfig& config, const Parameters& p, const mjModel* m, int body)
      : body_(body) {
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
    joint_ = FindFreeJoint(m, body, config.type);
    for (int leg = 0; leg < 4; ++leg) {
      const std::string prefix = kLegs[leg];
      roll_[leg] = FindActuator(m, prefix + "_hip_roll", config.type);
      pitch_[leg] = FindActuator(m, prefix + "_hip_pitch", config.type);
      knee_[leg] = FindActuator(m, prefix + "_knee", config.type);
    }
    neck_ = FindActuator(m, "neck_tilt", config.type);
    pan_ = FindActuator(m, "head_pan", config.type);
    tilt_ = FindActuator(m, "head_tilt", config.type);
  }

  void Reset(BehaviourContext& c) override {
    // stand above the ground at the centre, legs in the stance posture
    const double ground = GroundHeight(c.model, c.data, 0.0, 0.0);
    const double leg = 0.065 * 2 * std::cos(knee_bend_ / 2) + 0.013 + 0.02;
    SetPlanarPose(c.data, joint_, 0.0, 0.0, ground + leg + 0.005,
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

}  // namespace

std::vector<BehaviourEntry> QuadrupedBehaviours() {
  return {
      {{"quadruped-walk",
        "(d) a trot that turns towards the centre near the terrain's edge and to a random "
        "heading now and then; meanwhile one head joint at a time (chosen at random) sweeps to "
        "the far end of its range at a constant speed. Needs the actuators of quadruped.xml "
        "(`<leg>_hip_roll`, `<leg>_hip_pitch`, `<leg>_knee` for fl, fr, rl, rr; `neck_tilt`, `head_pan`, "
        "`head_tilt`).",
        {{"frequency", 0.8, "Hz, gait frequency"},
         {"hip_amplitude", 0.25, "rad, hip pitch swing"},
         {"knee_bend", 0.7, "rad, knee bend in stance"},
         {"knee_lift", 0.5, "rad, extra knee bend while a leg swings forward"},
         {"hip_splay", 0.06, "rad, hip roll outwards"},
         {"turn_roll", 0.3, "rad, hip roll sweep per unit of turn"},
         {"turn_slowdown", 0.7, "fraction of stride lost at the sharpest turn (<= 1)"},
         {"turn_gain", 0.8, "turn command per radian of heading error"},
         {"turn_max", 0.25, "largest turn command"},
         {"edge_radius", 0.4, "m, distance from the centre beyond which it turns back"},
         {"wander_interval", 15.0, "s, mean time between random new headings"},
         {"neck_nod", 0.0, "rad, a nod with the gait added to the neck"},
         {"neck_tilt_min", -0.3, "rad, the head scan's neck tilt range, low end"},
         {"neck_tilt_max", 1.4, "rad, neck tilt range, high end"},
         {"head_pan_max", 1.5, "rad, head pan range, either way"},
         {"head_tilt_min", -1.5, "rad, head tilt range, low end"},
         {"head_tilt_max", 0.8, "rad, head tilt range, high end"},
         {"head_scan_speed", 1.8, "rad/s, speed of a head sweep"},
         {"ramp", 1.0, "s, time over which the gait starts"}}},
       MakeBehaviour<QuadrupedWalk>},
  };
}

}  // namespace bodyschema::sim
