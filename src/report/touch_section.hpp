// The experiment report's section on touch (`experiment skin`): the skin
// conditions' final errors per method side by side, their error curves
// (Fig. 10) and each method's map of run 1 (Fig. 11).
#ifndef BODYSCHEMA_SRC_REPORT_TOUCH_SECTION_HPP_
#define BODYSCHEMA_SRC_REPORT_TOUCH_SECTION_HPP_

#include <filesystem>

#include "report/document.hpp"
#include "report/statistics.hpp"

namespace bodyschema::report {

// Adds the section (nothing when no skin condition ran). Throws
// std::runtime_error if gnuplot is missing or fails.
void AddTouch(Document& doc, const ExperimentSummary& summary,
              const std::filesystem::path& directory);

}  // namespace bodyschema::report

#endif  // BODYSCHEMA_SRC_REPORT_TOUCH_SECTION_HPP_
