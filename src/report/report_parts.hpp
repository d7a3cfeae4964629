// The pieces the experiment report's sections share: a robot's conditions,
// their curves' labels, every method's curve set and a run's step unit
// (defined in report_writer.cpp).
#ifndef BODYSCHEMA_SRC_REPORT_REPORT_PARTS_HPP_
#define BODYSCHEMA_SRC_REPORT_REPORT_PARTS_HPP_

#include <string>
#include <vector>

#include "report/figures.hpp"
#include "report/statistics.hpp"

namespace bodyschema::report {

// The conditions of `robot` ("khepera", "quadruped", "skin"), in the plan's order.
std::vector<const experiment::Condition*> ConditionsOf(const ExperimentSummary& s,
                                                       const std::string& robot);
// The conditions as an error figure's curves.
std::vector<CurveLabel> CurveLabels(const std::vector<const experiment::Condition*>& conditions);
// Every method's curves, the primary's untagged (drawn solid), the others
// tagged with their name (dashed).
std::vector<CurveSet> MethodCurveSets(const ExperimentSummary& s);
// "33.3333 ms each": a run's step, for an error figure's axis; "" for none.
std::string StepUnit(const experiment::RunResult* run);

}  // namespace bodyschema::report

#endif  // BODYSCHEMA_SRC_REPORT_REPORT_PARTS_HPP_
