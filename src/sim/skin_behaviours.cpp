// A finger stroking a tactile skin (a generated skin, or skin_patch.xml):
// straight strokes from random places in random directions at random
// speeds, lifted between them.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "sim/behaviour.hpp"
#include "sim/config_error.hpp"
#include "sim/model_helpers.hpp"

namespace bodyschema::sim {
namespace {

// The finger's three position servos (finger_x, finger_y, finger_z, joint
// coordinates from the finger body's rest pose) take their targets along a
// stroke; between strokes the finger rises by lift_height, moves to the
// next start and comes down, up and down at touch_speed (a finger dropped
// onto the skin would read an impact many times its press). The press: the
// fingertip's lowest point press_depth below the skin's top (the servos'
// stiffness turns it into a force, and the dome spreads it over the taxels
// under it). On a cylinder along x the press follows the surface's height
// under the fingertip as the stroke goes round it.
class FingerStrokes final : public Behaviour {
 public:
  FingerStrokes(const BehaviourConfig&, const Parameters& p, const mjModel* m, int)
      : speed_min_(p.Positive("speed_min")),
        speed_max_(p.Positive("speed_max")),
        lift_min_(p.NonNegative("lift_min")),
        lift_max_(p.NonNegative("lift_max")),
        press_depth_(p.NonNegative("press_depth")),
        lift_height_(p.Positive("lift_height")),
        area_half_(p.NonNegative("area_half")),
        area_margin_(p.NonNegative("area_margin")),
        stroke_min_(p.Positive("stroke_min")),
        stroke_max_(p.Positive("stroke_max")),
        touch_speed_(p.Positive("touch_speed")),
        shift_(p.NonNegative("shift")),
        shift_period_(p.Positive("shift_period")) {
    if (speed_max_ < speed_min_) p.Fail("speed_max", "must be >= speed_min");
    if (lift_max_ < lift_min_) p.Fail("lift_max", "must be >= lift_min");
    if (stroke_max_ < stroke_min_) p.Fail("stroke_max", "must be >= stroke_min");
    const int skin = FindBody(m, "skin", kName);
    const double top = SkinTop(m, skin);
    // finger, then finger1, finger2, ... while the model has them
    for (int f = 0; f == 0 || mj_name2id(m, mjOBJ_BODY, FingerName(f).c_str()) >= 0; ++f) {
      fingers_.push_back(MakeFinger(m, FingerName(f), top));
    }
    shift_actuator_ = mj_name2id(m, mjOBJ_ACTUATOR, "skin2_y");
    if (area_half_ > 0.0) {
      area_ = {area_half_, area_half_};
    } else {  // the outermost taxels', less the margin
      area_ = TaxelExtent(m, skin);
      for (double& half : area_) half -= area_margin_;
      if (!(area_[0] > 0.0 && area_[1] > 0.0)) {
        p.Fail("area_margin", "leaves no room for strokes within the skin's taxels");
      }
    }
  }
  void Reset(BehaviourContext& c) override {
    Shift(c, 0.0);
    for (Finger& f : fingers_) {
      f.target = {0.0, 0.0, Contact(f, 0.0) + lift_height_};
      f.height = f.target[2];
      f.lift_left = c.random->Uniform(lift_min_, lift_max_);
      f.stroke_left = 0.0;
      Apply(f, c);
    }
  }
  void Control(BehaviourContext& c) override {
    Shift(c, c.time + c.step);
    for (Finger& f : fingers_) {
      Control(f, c);
      Apply(f, c);
    }
  }

 private:
  static constexpr const char* kName = "finger-strokes";
  // One finger's servos and stroke.
  struct Finger {
    int actuator[3] = {-1, -1, -1};
    // finger_z where the fingertip touches a box skin's top, or a cylinder's axis
    double contact = 0.0;
    std::array<double, 3> target{};
    double height = 0.0;  // where target[2] is heading
    std::array<double, 2> direction{};
    double speed = 0.0, stroke_left = 0.0, lift_left = 0.0;
  };

  // a second patch's servo (skin2_y), where the model has one: to and fro
  // along y, shift * sin(2 pi t / shift_period), from the truth's pose at 0
  void Shift(BehaviourContext& c, double time) const {
    if (shift_actuator_ < 0) return;
    c.data->ctrl[shift_actuator_] = shift_ * std::sin(2 * kPi * time / shift_period_);
  }

  static std::string FingerName(int f) { return f == 0 ? "finger" : "finger" + std::to_string(f); }

  // The skin's top: a box's, or a cylinder's axis height (radius_ set).
  double SkinTop(const mjModel* m, int skin) {
    double top = -INFINITY;
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] == skin && m->geom_type[g] == mjGEOM_BOX) {
        top = std::max(
            top, m->body_pos[3 * skin + 2] + m->geom_pos[3 * g + 2] + m->geom_size[3 * g + 2]);
      }
      if (m->geom_bodyid[g] == skin && m->geom_type[g] == mjGEOM_CYLINDER && radius_ == 0.0) {
        if (!AlongX(m->geom_quat + 4 * g)) {
          throw ConfigError("finger-strokes: the skin's cylinder must lie along x");
        }
        radius_ = m->geom_size[3 * g];
        top = m->body_pos[3 * skin + 2] + m->geom_pos[3 * g + 2];
      }
    }
    if (!std::isfinite(top)) {
      throw ConfigError("finger-strokes needs a box or cylinder geom on body 'skin'");
    }
    return top;
  }

  // The finger body `name`, its servos NAME_x, NAME_y, NAME_z, and where its
  // fingertip's lowest point meets the skin's `top`, in its joints' frame.
  static Finger MakeFinger(const mjModel* m, const std::string& name, double top) {
    Finger f;
    for (int axis = 0; axis < 3; ++axis) {
      f.actuator[axis] = FindActuator(m, name + "_" + "xyz"[axis], kName);
    }
    const int body = FindBody(m, name, kName);
    double lowest = INFINITY;
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] == body) {
        lowest = std::min(lowest, m->geom_pos[3 * g + 2] - m->geom_rbound[g]);
      }
    }
    if (!std::isfinite(lowest)) throw ConfigError("finger-strokes needs geoms on '" + name + "'");
    f.contact = top - (m->body_pos[3 * body + 2] + lowest);
    return f;
  }

  void Control(Finger& f, BehaviourContext& c) const {
    if (f.stroke_left > 0.0) {
      const double step = std::min(f.stroke_left, f.speed * c.step);
      f.target[0] += step * f.direction[0];
      f.target[1] += step * f.direction[1];
      f.stroke_left -= step;
      if (f.stroke_left <= 0.0) {  // lift (above the skin's top), then choose the next stroke
        f.height = Contact(f, 0.0) + lift_height_;
        f.lift_left = c.random->Uniform(lift_min_, lift_max_);
      } else if (radius_ > 0.0) {
        f.height = Contact(f, f.target[1]) - press_depth_;
      }
    } else if ((f.lift_left -= c.step) <= 0.0 && f.target[2] >= Contact(f, 0.0)) {
      // (clear of the top: on a cylinder the way to the next start may pass over it)
      const double angle = c.random->Uniform(0.0, 2 * kPi);
      f.target[0] = c.random->Uniform(-area_[0], area_[0]);
      f.target[1] = c.random->Uniform(-area_[1], area_[1]);
      f.height = Contact(f, f.target[1]) - press_depth_;
      f.direction = {std::cos(angle), std::sin(angle)};
      f.speed = c.random->Uniform(speed_min_, speed_max_);
      f.stroke_left = c.random->Uniform(stroke_min_, stroke_max_);
    }
    const double climb = touch_speed_ * c.step;
    f.target[2] += std::clamp(f.height - f.target[2], -climb, climb);
  }

  // finger_z where the fingertip touches the skin above lateral position y
  double Contact(const Finger& f, double y) const {
    if (radius_ == 0.0) return f.contact;
    return f.contact + std::sqrt(std::max(radius_ * radius_ - y * y, 0.0));
  }
  // whether a geom's quaternion turns its z axis (a cylinder's) onto +-x
  static bool AlongX(const mjtNum* quat) {
    mjtNum z[3], local[3] = {0, 0, 1};
    mju_rotVecQuat(z, local, quat);
    return std::abs(std::abs(z[0]) - 1.0) < 1e-6;
  }
  // the largest |x| and |y| of the taxel* sites of the skin and of its
  // children (a second patch), in the skin's frame at rest
  static std::array<double, 2> TaxelExtent(const mjModel* m, int skin) {
    std::array<double, 2> extent{0.0, 0.0};
    for (int s = 0; s < m->nsite; ++s) {
      const char* site = mj_id2name(m, mjOBJ_SITE, s);
      const int body = m->site_bodyid[s];
      if ((body != skin && m->body_parentid[body] != skin) || !site ||
          std::string(site).rfind("taxel", 0) != 0) {
        continue;
      }
      for (int axis = 0; axis < 2; ++axis) {
        const double offset = body == skin ? 0.0 : m->body_pos[3 * body + axis];
        extent[axis] = std::max(extent[axis], std::abs(m->site_pos[3 * s + axis] + offset));
      }
    }
    return extent;
  }
  static void Apply(const Finger& f, BehaviourContext& c) {
    for (int axis = 0; axis < 3; ++axis) c.data->ctrl[f.actuator[axis]] = f.target[axis];
  }

  double speed_min_, speed_max_, lift_min_, lift_max_, press_depth_, lift_height_, area_half_,
      area_margin_, stroke_min_, stroke_max_, touch_speed_, shift_, shift_period_;
  int shift_actuator_ = -1;
  double radius_ = 0.0;           // the cylinder's, m; 0 = a box
  std::array<double, 2> area_{};  // half-sides of the rectangle strokes start in, m
  std::vector<Finger> fingers_;
};

}  // namespace

std::vector<BehaviourEntry> SkinBehaviours() {
  return {
      {{"finger-strokes",
        "a finger strokes a tactile skin (a scenario's generated skin, or skin_patch.xml): "
        "straight strokes from a random point of the rectangle of the outermost taxels less "
        "area_margin (or the square of half-side area_half) round the skin's centre, in a "
        "random direction, at a random speed, pressed press_depth into the skin (following a "
        "cylinder's surface); lifted by lift_height (down and up at touch_speed) for a random "
        "time between strokes. Needs the body 'skin' (a box geom, or a cylinder along x, "
        "taxel* sites with touch sensors), the body 'finger' on three slide joints and the "
        "position servos finger_x, finger_y and finger_z; finger1, finger2, ... with theirs "
        "(finger1_x, ...) stroke too, each on its own. A second patch's servo skin2_y, where "
        "the model has one, shifts it by shift sin(2 pi t / shift_period).",
        {{"speed_min", 0.05, "m/s, the slowest stroke"},
         {"speed_max", 0.15, "m/s, the fastest stroke"},
         {"lift_min", 0.1, "s, the shortest pause between strokes"},
         {"lift_max", 0.4, "s, the longest pause"},
         {"press_depth", 0.004, "m the fingertip is pressed into the skin"},
         {"lift_height", 0.02, "m the finger rises between strokes"},
         {"area_half", 0, "m, half the side of the square strokes start in; 0 = from the taxels"},
         {"area_margin", 0.015, "m strokes start inside the outermost taxels, with area_half 0"},
         {"stroke_min", 0.05, "m, the shortest stroke"},
         {"stroke_max", 0.15, "m, the longest stroke"},
         {"touch_speed", 0.05, "m/s the finger comes down and rises at"},
         {"shift", 0.03, "m, the amplitude of a second patch's shift along y (servo skin2_y)"},
         {"shift_period", 20, "s, the period of that shift"}}},
       MakeBehaviour<FingerStrokes>},
  };
}

}  // namespace bodyschema::sim
