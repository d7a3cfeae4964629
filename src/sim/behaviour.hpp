// Behaviours: what drives the robot each control step, and the registry of
// the built-in ones (one table: names, parameters, defaults, factories).
// Internal to the sim.
#ifndef BODYSCHEMA_SRC_SIM_BEHAVIOUR_HPP_
#define BODYSCHEMA_SRC_SIM_BEHAVIOUR_HPP_

#include <mujoco/mujoco.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bodyschema/sim.hpp"
#include "sim/random.hpp"

namespace bodyschema::sim {

struct BehaviourContext {
  const mjModel* model = nullptr;
  mjData* data = nullptr;
  Random* random = nullptr;
  int base_body = -1;
  double time = 0.0;  // s, at the start of this control step
  double step = 0.0;  // s
};

class Behaviour {
 public:
  virtual ~Behaviour() = default;
  // Places the robot(s) at the start (sets qpos); the simulation then settles.
  virtual void Reset(BehaviourContext& context) = 0;
  // Sets the controls for the coming control step (or, when kinematic(), the
  // pose itself).
  virtual void Control(BehaviourContext& context) = 0;
  // True when the behaviour sets poses directly and physics is not stepped.
  virtual bool kinematic() const { return false; }
};

// A behaviour's numeric parameters: the registry's defaults with the
// scenario's values on top. Unknown names and broken constraints throw
// ConfigError naming 'behaviour.<name>'.
class Parameters {
 public:
  Parameters(const BehaviourConfig& config, const std::vector<BehaviourParameterInfo>& defaults);
  double operator[](const std::string& name) const { return values_.at(name); }
  double Positive(const std::string& name) const;
  double NonNegative(const std::string& name) const;
  [[noreturn]] void Fail(const std::string& name, const std::string& message) const;

 private:
  std::map<std::string, double> values_;
};

using BehaviourFactory = std::unique_ptr<Behaviour> (*)(const BehaviourConfig& config,
                                                         const Parameters& parameters,
                                                         const mjModel* model, int base_body);

// The factory of a behaviour class constructed from (config, parameters,
// model, base_body).
template <typename T>
std::unique_ptr<Behaviour> MakeBehaviour(const BehaviourConfig& config, const Parameters& parameters,
                                         const mjModel* model, int base_body) {
  return std::make_unique<T>(config, parameters, model, base_body);
}

// One built-in behaviour: what BuiltInBehaviours() shows, and how to build it.
struct BehaviourEntry {
  BehaviourInfo info;
  BehaviourFactory create = nullptr;
};

// Every built-in behaviour, in a fixed order; one table per robot family.
const std::vector<BehaviourEntry>& BehaviourRegistry();
std::vector<BehaviourEntry> KheperaBehaviours();    // khepera_behaviours.cpp
std::vector<BehaviourEntry> QuadrupedBehaviours();  // quadruped_behaviours.cpp
std::vector<BehaviourEntry> GenericBehaviours();    // generic_behaviours.cpp
std::vector<BehaviourEntry> SkinBehaviours();       // skin_behaviours.cpp

// Checks the parameters against the model and builds the behaviour; throws
// ConfigError.
std::unique_ptr<Behaviour> CreateBehaviour(const BehaviourConfig& config, const mjModel* model,
                                           int base_body);

}  // namespace bodyschema::sim

#endif  // BODYSCHEMA_SRC_SIM_BEHAVIOUR_HPP_
