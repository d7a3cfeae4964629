// Behaviours: what drives the robot each control step. Internal to the sim.
#ifndef BODYSCHEMA_SRC_SIM_BEHAVIOUR_HPP_
#define BODYSCHEMA_SRC_SIM_BEHAVIOUR_HPP_

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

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

// Checks the parameters against the model (throws InputError naming the
// scenario file and the parameter) and builds the behaviour.
std::unique_ptr<Behaviour> CreateBehaviour(const BehaviourConfig& config, const mjModel* model,
                                           int base_body, const std::string& scenario_file);

}  // namespace bodyschema::sim

#endif  // BODYSCHEMA_SRC_SIM_BEHAVIOUR_HPP_
