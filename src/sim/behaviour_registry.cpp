// The registry of built-in behaviours, their parameters and the factory.
#include <algorithm>

#include "bodyschema/nearest_name.hpp"
#include "sim/behaviour.hpp"
#include "sim/config_error.hpp"

namespace bodyschema::sim {

Parameters::Parameters(const BehaviourConfig& config,
                       const std::vector<BehaviourParameterInfo>& defaults) {
  for (const BehaviourParameterInfo& p : defaults) values_[p.name] = p.default_value;
  std::vector<std::string> known;
  for (const BehaviourParameterInfo& p : defaults) known.push_back(p.name);
  for (const auto& [name, value] : config.parameters) {
    if (!values_.count(name)) {
      Fail(name, "unknown parameter for " + config.type + DidYouMean(name, known));
    }
    values_[name] = value;
  }
}

double Parameters::Positive(const std::string& name) const {
  if (!(values_.at(name) > 0.0)) Fail(name, "must be > 0");
  return values_.at(name);
}

double Parameters::NonNegative(const std::string& name) const {
  if (!(values_.at(name) >= 0.0)) Fail(name, "must be >= 0");
  return values_.at(name);
}

void Parameters::Fail(const std::string& name, const std::string& message) const {
  throw ConfigError("'behaviour." + name + "': " + message);
}

const std::vector<BehaviourEntry>& BehaviourRegistry() {
  static const std::vector<BehaviourEntry> registry = [] {
    std::vector<BehaviourEntry> all;
    for (auto family :
         {KheperaBehaviours, QuadrupedBehaviours, SkinBehaviours, GenericBehaviours}) {
      for (BehaviourEntry& entry : family()) all.push_back(std::move(entry));
    }
    return all;
  }();
  return registry;
}

std::unique_ptr<Behaviour> CreateBehaviour(const BehaviourConfig& config, const mjModel* model,
                                           int base_body) {
  const auto& registry = BehaviourRegistry();
  const auto entry = std::find_if(registry.begin(), registry.end(),
                                  [&](const BehaviourEntry& e) { return e.info.name == config.type; });
  if (entry == registry.end()) {
    throw ConfigError("'behaviour.type': unknown behaviour '" + config.type + "'");
  }
  const Parameters parameters(config, entry->info.parameters);
  return entry->create(config, parameters, model, base_body);
}

}  // namespace bodyschema::sim

std::vector<bodyschema::BehaviourInfo> bodyschema::BuiltInBehaviours() {
  std::vector<BehaviourInfo> list;
  for (const sim::BehaviourEntry& entry : sim::BehaviourRegistry()) list.push_back(entry.info);
  return list;
}
