// A mistake in a scenario or its models, found while parsing or building:
// the message names the key ("'behaviour.speed': must be > 0") but not the
// file. The one place that reads the file (LoadScenario, Simulation's
// constructor) turns it into an InputError naming the file. Internal.
#ifndef BODYSCHEMA_SRC_SIM_CONFIG_ERROR_HPP_
#define BODYSCHEMA_SRC_SIM_CONFIG_ERROR_HPP_

#include <stdexcept>

namespace bodyschema::sim {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace bodyschema::sim

#endif  // BODYSCHEMA_SRC_SIM_CONFIG_ERROR_HPP_
