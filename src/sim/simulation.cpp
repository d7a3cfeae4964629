// One simulation: the scenario's MJCF files composed into one model, the
// light sensor model, and the control loop.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include "bodyschema/error.hpp"
#include "bodyschema/format.hpp"
#include "bodyschema/sensor_names.hpp"
#include "bodyschema/sim.hpp"
#include "sim/behaviour.hpp"
#include "sim/config_error.hpp"
#include "sim/random.hpp"

namespace bodyschema {
namespace {

// MuJoCo's default error handler waits for Enter and exits; ours throws, and
// warnings are counted in mjData instead of printed.
[[noreturn]] void ThrowMujocoError(const char* message) {
  throw std::runtime_error(std::string("MuJoCo: ") + message);
}
void IgnoreMujocoWarning(const char*) {}

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowMujocoError;
    mju_user_warning = IgnoreMujocoWarning;
  });
}

// `text` as the file `name` of `vfs` (MuJoCo's virtual files, read before the disk).
void AddVirtualFile(mjVFS* vfs, const char* name, const std::string& text) {
  if (mj_makeEmptyFileVFS(vfs, name, static_cast<int>(text.size())) != 0) {
    throw std::runtime_error(std::string("MuJoCo: cannot create the virtual model file ") + name);
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs, name)], text.data(), text.size());
}

// A ray that starts on a surface hits it at once: start this far out.
constexpr double kRayOffset = 1e-4;  // m

// Streams of the scenario seed.
enum Stream : uint64_t { kNoise = 1, kBehaviour = 2, kTerrain = 3 };

// Smooth random heights in [0, bump_height]: a sum of Gaussian bumps, drawn
// from the seed. Row r of the height field maps to y, column c to x.
void FillTerrain(mjModel* m, int hfield, double bump_height, uint64_t seed) {
  sim::Random random(seed, kTerrain);
  const int rows = m->hfield_nrow[hfield], cols = m->hfield_ncol[hfield];
  float* data = m->hfield_data + m->hfield_adr[hfield];
  struct Bump { double x, y, sigma, height; };
  std::vector<Bump> bumps(40);
  for (Bump& b : bumps) {
    b = {random.Uniform(-1.1, 1.1), random.Uniform(-1.1, 1.1), random.Uniform(0.08, 0.25),
         random.Uniform(-1.0, 1.0)};
  }
  std::vector<double> h(static_cast<size_t>(rows) * cols, 0.0);
  double lo = 1e300, hi = -1e300;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double x = -1.0 + 2.0 * c / (cols - 1), y = -1.0 + 2.0 * r / (rows - 1);
      double v = 0.0;
      for (const Bump& b : bumps) {
        v += b.height * std::exp(-((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y)) /
                                 (2 * b.sigma * b.sigma));
      }
      h[static_cast<size_t>(r) * cols + c] = v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  for (size_t k = 0; k < h.size(); ++k) {
    data[k] = static_cast<float>(hi > lo ? bump_height * (h[k] - lo) / (hi - lo) : 0.0);
  }
}

}  // namespace

struct Simulation::Impl {
  Scenario scenario;
  mjModel* model = nullptr;
  mjData* data = nullptr;
  std::vector<int> sites;
  // per sensor: the sensordata address of a taxel's touch sensor; -1 for a light sensor
  std::vector<int> touch_address;
  std::vector<std::string> names, bodies;
  int base_body = -1;
  std::unique_ptr<sim::Behaviour> behaviour;
  sim::Random noise_random{0, kNoise};
  sim::Random behaviour_random{0, kBehaviour};
  std::vector<double> readings, clean;
  int64_t steps_done = 0;
  int64_t facing = 0, shadowed = 0;  // readings with n . l > 0, and of those blocked
  // the moved sensor's index in `sites` (-1: none), its site before and after
  int moved = -1;
  bool model_sensors_on = true;  // unless the model's own flags disable them
  std::array<mjtNum, 3> original_position{}, moved_position{};
  std::array<mjtNum, 4> moved_quaternion{};

  ~Impl() {
    if (data) mj_deleteData(data);
    if (model) mj_deleteModel(model);
  }

  void Load() {
    // compose: one file including the generated skin, then every model file
    std::string xml = "<mujoco model=\"" + EscapeXml(scenario.name) + "\">\n";
    const char* kSkin = "generated_skin.xml";
    if (scenario.skin.rows > 0) xml += std::string("  <include file=\"") + kSkin + "\"/>\n";
    for (const std::string& file : scenario.model_files) {
      xml += "  <include file=\"" + EscapeXml(file) + "\"/>\n";
    }
    xml += "</mujoco>\n";
    auto vfs = std::make_unique<mjVFS>();  // ~2 MB: on the heap
    mj_defaultVFS(vfs.get());
    const char* kMain = "scenario.xml";
    AddVirtualFile(vfs.get(), kMain, xml);
    if (scenario.skin.rows > 0) AddVirtualFile(vfs.get(), kSkin, GeneratedSkinModel(scenario.skin));
    char error[1024] = "";
    {
      // the MJCF parser of MuJoCo 2.2 is not documented as thread-safe
      static std::mutex parser;
      std::lock_guard<std::mutex> lock(parser);
      model = mj_loadXML(kMain, vfs.get(), error, sizeof error);
    }
    mj_deleteVFS(vfs.get());
    if (!model) throw sim::ConfigError(std::string("MuJoCo: ") + error);
    model->opt.timestep = scenario.step / scenario.physics_substeps;
    model_sensors_on = !(model->opt.disableflags & mjDSBL_SENSOR);

    if (!scenario.terrain_hfield.empty()) {
      const int hfield = mj_name2id(model, mjOBJ_HFIELD, scenario.terrain_hfield.c_str());
      if (hfield < 0) {
        throw sim::ConfigError("'terrain.hfield': no height field named '" +
                               scenario.terrain_hfield + "'");
      }
      FillTerrain(model, hfield, scenario.terrain_bump_height, scenario.seed);
    }
    data = mj_makeData(model);

    for (int s = 0; s < model->nsite; ++s) {
      const char* name = mj_id2name(model, mjOBJ_SITE, s);
      const bool light = name && std::strncmp(name, "light", 5) == 0;
      const bool taxel = name && std::strncmp(name, "taxel", 5) == 0;
      if (!light && !taxel) continue;
      sites.push_back(s);
      names.push_back(name);
      bodies.push_back(mj_id2name(model, mjOBJ_BODY, model->site_bodyid[s]));
      touch_address.push_back(light ? -1 : TouchSensorAddress(s, name));
    }
    if (sites.empty()) {
      throw sim::ConfigError(
          "the model has no light sensor or taxel (a site named light* or taxel*)");
    }
    for (size_t k = 0; k < sites.size(); ++k) {
      // a recording's header must read back: the rules of every input's names
      if (auto problem = SensorNameProblem(names[k])) {
        throw sim::ConfigError("site '" + ShownName(names[k]) + "' " + *problem +
                               ": it cannot name a sensor");
      }
      const mjtNum* pos = model->site_pos + 3 * sites[k];
      const mjtNum* quat = model->site_quat + 4 * sites[k];
      if (!std::isfinite(pos[0] + pos[1] + pos[2]) ||
          !std::isfinite(quat[0] + quat[1] + quat[2] + quat[3])) {
        throw sim::ConfigError("site '" + names[k] + "' has a non-finite position or orientation");
      }
    }
    if (!scenario.base_body.empty()) {
      base_body = mj_name2id(model, mjOBJ_BODY, scenario.base_body.c_str());
      if (base_body <= 0) {
        throw sim::ConfigError("'base_body': no body named '" + scenario.base_body + "'");
      }
    } else {
      base_body = model->site_bodyid[sites[0]];
      while (model->body_parentid[base_body] != 0) base_body = model->body_parentid[base_body];
    }
    if (base_body == 0) {
      throw sim::ConfigError("the light sensors sit on the world body, not a robot");
    }
    PrepareMove();
    noise_random = sim::Random(scenario.seed, kNoise);
    behaviour_random = sim::Random(scenario.seed, kBehaviour);
    behaviour = sim::CreateBehaviour(scenario.behaviour, model, base_body);
    readings.assign(sites.size(), 0.0);
    clean.assign(sites.size(), 0.0);

    sim::BehaviourContext context = Context();
    behaviour->Reset(context);
    mj_forward(model, data);
    ReadSensors();
  }

  // Where the touch sensor on taxel site `site` writes its force.
  int TouchSensorAddress(int site, const char* name) const {
    for (int k = 0; k < model->nsensor; ++k) {
      if (model->sensor_type[k] == mjSENS_TOUCH && model->sensor_objid[k] == site) {
        return model->sensor_adr[k];
      }
    }
    throw sim::ConfigError("taxel site '" + std::string(name) +
                           "' has no touch sensor (<touch site=\"" + name + "\"/>)");
  }

  // A taxel's reading: its force against the scenario's full scale (binary:
  // above the threshold or not), noise before the threshold.
  void ReadTaxel(size_t k) {
    const TouchReading& touch = scenario.touch;
    const double value = data->sensordata[touch_address[k]] / touch.full_scale;
    const double noisy =
        value + (scenario.noise > 0.0 ? scenario.noise * noise_random.Normal() : 0.0);
    clean[k] = touch.binary ? (value > touch.threshold ? 1.0 : 0.0) : value;
    readings[k] = touch.binary ? (noisy > touch.threshold ? 1.0 : 0.0) : noisy;
    if (!std::isfinite(noisy)) {
      throw std::runtime_error("taxel '" + names[k] + "' read a non-finite force at step " +
                               std::to_string(steps_done) +
                               " (the simulation is unstable; see MuJoCo's warnings)");
    }
  }

  // The site's pose after scenario.move_sensor: turned about its body's z
  // axis, then shifted.
  void PrepareMove() {
    const SensorMove& move = scenario.move_sensor;
    if (move.sensor.empty()) return;
    const auto found = std::find(names.begin(), names.end(), move.sensor);
    if (found == names.end()) {
      throw sim::ConfigError("'move_sensor.sensor': no light sensor '" + move.sensor +
                             "' in the model (it has " + names.front() + " .. " + names.back() +
                             ")");
    }
    if (move.at_step >= scenario.steps) {
      throw sim::ConfigError("'move_sensor.at_step': " + std::to_string(move.at_step) +
                             " is not before the run's end (" + std::to_string(scenario.steps) +
                             " steps)");
    }
    moved = static_cast<int>(found - names.begin());
    const int s = sites[static_cast<size_t>(moved)];
    const double half = 0.5 * move.angle * std::numbers::pi / 180.0;
    const mjtNum turn[4] = {std::cos(half), 0.0, 0.0, std::sin(half)};
    std::copy(model->site_pos + 3 * s, model->site_pos + 3 * s + 3, original_position.begin());
    mjtNum position[3];
    mju_rotVecQuat(position, original_position.data(), turn);
    for (int c = 0; c < 3; ++c) moved_position[c] = position[c] + move.offset[c];
    mju_mulQuat(moved_quaternion.data(), turn, model->site_quat + 4 * s);
    mju_normalize4(moved_quaternion.data());
  }

  void ApplyMove() {
    const int s = sites[static_cast<size_t>(moved)];
    std::copy(moved_position.begin(), moved_position.end(), model->site_pos + 3 * s);
    std::copy(moved_quaternion.begin(), moved_quaternion.end(), model->site_quat + 4 * s);
  }

  sim::BehaviourContext Context() {
    sim::BehaviourContext c;
    c.model = model;
    c.data = data;
    c.random = &behaviour_random;
    c.base_body = base_body;
    c.time = static_cast<double>(steps_done) * scenario.step;
    c.step = scenario.step;
    return c;
  }

  // reading = max(0, n . l) if the segment to the light is clear, else 0
  void ReadSensors() {
    const double* light = scenario.light.data();
    for (size_t k = 0; k < sites.size(); ++k) {
      if (touch_address[k] >= 0) {
        ReadTaxel(k);
        continue;
      }
      const int s = sites[k];
      const mjtNum* p = data->site_xpos + 3 * s;
      const mjtNum* r = data->site_xmat + 9 * s;
      const mjtNum normal[3] = {r[2], r[5], r[8]};  // the site's z axis
      mjtNum to_light[3] = {light[0] - p[0], light[1] - p[1], light[2] - p[2]};
      const double distance = mju_norm3(to_light);
      double value = 0.0;
      if (distance > 0.0) {
        const double cosine = mju_dot3(normal, to_light) / distance;
        if (cosine > 0.0) {
          const mjtNum start[3] = {p[0] + kRayOffset * normal[0], p[1] + kRayOffset * normal[1],
                                   p[2] + kRayOffset * normal[2]};
          const mjtNum vec[3] = {light[0] - start[0], light[1] - start[1], light[2] - start[2]};
          int geom = -1;
          const mjtNum hit = mj_ray(model, data, start, vec, nullptr, 1, -1, &geom);
          const bool blocked = hit >= 0.0 && hit < 1.0;
          value = blocked ? 0.0 : cosine;
          ++facing;
          shadowed += blocked ? 1 : 0;
        }
      }
      clean[k] = value;
      readings[k] = value + (scenario.noise > 0.0 ? scenario.noise * noise_random.Normal() : 0.0);
      // a simulation gone wrong (NaN poses) must not reach a recording
      if (!std::isfinite(readings[k])) {
        throw std::runtime_error("sensor '" + names[k] + "' read a non-finite value at step " +
                                 std::to_string(steps_done) +
                                 " (the simulation is unstable; see MuJoCo's warnings)");
      }
    }
  }

  void Step() {
    // row k of a recording is read after k steps: rows at_step on see the moved site
    if (moved >= 0 && steps_done + 1 == scenario.move_sensor.at_step) ApplyMove();
    sim::BehaviourContext context = Context();
    behaviour->Control(context);
    if (behaviour->kinematic()) {
      mj_forward(model, data);
      data->time += scenario.step;
    } else {
      // the sensors (the taxels' touch, most of a large skin's time) only in
      // the last substep, whose values are read: they do not act on the physics
      for (int k = 0; k < scenario.physics_substeps; ++k) {
        if (k + 1 < scenario.physics_substeps || !model_sensors_on) {
          model->opt.disableflags |= mjDSBL_SENSOR;
        } else {
          model->opt.disableflags &= ~mjDSBL_SENSOR;
        }
        mj_step(model, data);
      }
      mj_kinematics(model, data);  // mj_step leaves the poses of before the step
    }
    ++steps_done;
    ReadSensors();
  }
};

Simulation::Simulation(const Scenario& scenario) : impl_(std::make_unique<Impl>()) {
  InstallMujocoHandlers();
  impl_->scenario = scenario;
  try {
    impl_->Load();
  } catch (const sim::ConfigError& e) {
    throw InputError(scenario.file, 0, 0, e.what());  // the file named once, here
  }
}

Simulation::~Simulation() = default;

const std::vector<std::string>& Simulation::sensor_names() const { return impl_->names; }
const std::vector<std::string>& Simulation::sensor_bodies() const { return impl_->bodies; }

Matrix Simulation::SensorPositionsInBody() const {
  Matrix out(static_cast<int>(impl_->sites.size()), 3);
  for (size_t k = 0; k < impl_->sites.size(); ++k) {
    for (int c = 0; c < 3; ++c) out(static_cast<int>(k), c) = impl_->model->site_pos[3 * impl_->sites[k] + c];
  }
  return out;
}

Matrix Simulation::SensorPositionsBeforeMove() const {
  Matrix out = SensorPositionsInBody();
  if (impl_->moved >= 0) {
    for (int c = 0; c < 3; ++c) out(impl_->moved, c) = impl_->original_position[c];
  }
  return out;
}

Matrix Simulation::SensorPositionsAfterMove() const {
  Matrix out = SensorPositionsInBody();
  if (impl_->moved >= 0) {
    for (int c = 0; c < 3; ++c) out(impl_->moved, c) = impl_->moved_position[c];
  }
  return out;
}

void Simulation::Step() { impl_->Step(); }
int64_t Simulation::steps_done() const { return impl_->steps_done; }
double Simulation::time() const {
  return static_cast<double>(impl_->steps_done) * impl_->scenario.step;
}
std::span<const double> Simulation::readings() const { return impl_->readings; }
std::span<const double> Simulation::clean_readings() const { return impl_->clean; }

double Simulation::shadowed_fraction() const {
  return impl_->facing > 0 ? static_cast<double>(impl_->shadowed) / impl_->facing : 0.0;
}

Pose Simulation::base_pose() const {
  Pose pose;
  const int b = impl_->base_body;
  for (int c = 0; c < 3; ++c) pose.position[c] = impl_->data->xpos[3 * b + c];
  for (int c = 0; c < 4; ++c) pose.quaternion[c] = impl_->data->xquat[4 * b + c];
  return pose;
}

double Simulation::base_uprightness() const {
  return impl_->data->xmat[9 * impl_->base_body + 8];
}

std::vector<std::string> Simulation::warnings() const {
  static const char* kNames[mjNWARNING] = {
      "inertia matrix is too close to singular", "contact buffer is full",
      "constraint buffer is full", "VS buffer is full", "bad qpos (NaN or too large)",
      "bad qvel (NaN or too large)", "bad qacc (NaN or too large)", "bad ctrl (NaN or too large)"};
  std::vector<std::string> out;
  for (int k = 0; k < mjNWARNING; ++k) {
    if (impl_->data->warning[k].number > 0) {
      out.push_back(std::string("MuJoCo warning: ") + kNames[k] + " (" +
                    std::to_string(impl_->data->warning[k].number) + " times)");
    }
  }
  return out;
}

}  // namespace bodyschema
