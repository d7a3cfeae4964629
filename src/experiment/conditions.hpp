// The paper's conditions (section 3, experiment I).
#ifndef BODYSCHEMA_SRC_EXPERIMENT_CONDITIONS_HPP_
#define BODYSCHEMA_SRC_EXPERIMENT_CONDITIONS_HPP_

#include <vector>

#include "experiment/results.hpp"

namespace bodyschema::experiment {

// rotate, random, avoid, follow (khepera preset) and quadruped (quadruped preset).
std::vector<Condition> PaperConditions();

}  // namespace bodyschema::experiment

#endif  // BODYSCHEMA_SRC_EXPERIMENT_CONDITIONS_HPP_
