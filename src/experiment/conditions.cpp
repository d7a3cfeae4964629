#include "experiment/conditions.hpp"

namespace bodyschema::experiment {

std::vector<Condition> PaperConditions() {
  const EstimatorOptions khepera = EstimatorOptions::Khepera();
  const EstimatorOptions quadruped = EstimatorOptions::Quadruped();
  return {
      {"rotate", "(a) rotation", "khepera-rotate", "khepera", khepera},
      {"random", "(b) random", "khepera-random", "khepera", khepera},
      {"avoid", "(c) obstacle avoidance", "khepera-avoid", "khepera", khepera},
      {"follow", "following", "khepera-follow", "khepera", khepera},
      {"quadruped", "(d) quadruped walking", "quadruped-walk", "quadruped", quadruped},
  };
}

std::vector<Condition> TwoPartConditions() {
  return {
      {"turret", "Khepera with a turret", "khepera-turret", "khepera", EstimatorOptions::Khepera()},
      {"turret-scan", "Khepera with a scanning turret", "khepera-turret-scan", "khepera",
       EstimatorOptions::Khepera()},
      // 10,000 steps, not the walk's 40,000: the parts are found by then
      // (bench/parts.py --steps 10000: every method, 20 of 20 seeds), and the
      // runs were a quarter of the main job's time
      {"two-part", "quadruped, torso and head", "quadruped-two-part", "quadruped",
       EstimatorOptions::Quadruped(), 0, 10000},
  };
}

std::vector<Condition> SkinConditions() {
  return {
      {"skin", "skin stroke, pressure", "skin-stroke", "skin", EstimatorOptions::Khepera(), 500},
      {"skin-binary", "skin stroke, binary", "skin-stroke-binary", "skin",
       EstimatorOptions::Khepera(), 500},
  };
}

}  // namespace bodyschema::experiment
