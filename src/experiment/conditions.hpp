// The paper's conditions (section 3, experiment I).
#ifndef BODYSCHEMA_SRC_EXPERIMENT_CONDITIONS_HPP_
#define BODYSCHEMA_SRC_EXPERIMENT_CONDITIONS_HPP_

#include <vector>

#include "experiment/results.hpp"

namespace bodyschema::experiment {

// rotate, random, avoid, follow (khepera preset) and quadruped (quadruped preset).
std::vector<Condition> PaperConditions();
// Robots of two parts that move relative to each other, for body parts:
// turret (khepera-turret, khepera preset), turret-scan (khepera-turret-scan)
// and two-part (quadruped-two-part, quadruped preset, 10,000 steps).
std::vector<Condition> TwoPartConditions();
// Touch, beyond the paper: a finger stroking a patch of 256 taxels, its
// pressure (skin-stroke) and binary readings (skin-stroke-binary), khepera
// preset (`experiment skin`).
std::vector<Condition> SkinConditions();

}  // namespace bodyschema::experiment

#endif  // BODYSCHEMA_SRC_EXPERIMENT_CONDITIONS_HPP_
