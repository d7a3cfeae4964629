// estimate --frame (output_frame.hpp).
#include "cli/output_frame.hpp"

#include <algorithm>
#include <stdexcept>

#include "bodyschema/error.hpp"
#include "bodyschema/format.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/nearest_name.hpp"
#include "bodyschema/sensor_names.hpp"
#include "cli/commands.hpp"

namespace bodyschema::cli {

namespace {

constexpr const char* kAnchorRoles[] = {"at the origin", "on the +x axis",
                                        "in the xy plane at y > 0", "at z > 0"};

std::vector<std::string> SplitAtCommas(const std::string& text) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t comma; (comma = text.find(',', start)) != std::string::npos; start = comma + 1) {
    parts.push_back(text.substr(start, comma - start));
  }
  parts.push_back(text.substr(start));
  return parts;
}

void PlanAnchors(const std::string& list, const std::string& flag,
                 const std::vector<std::string>& names, int dim, OutputFrame* frame) {
  const std::vector<std::string> given = SplitAtCommas(list);
  const int fewest = dim == 1 ? 2 : dim == 2 ? 2 : 3, most = dim + 1;
  if (static_cast<int>(given.size()) < fewest || static_cast<int>(given.size()) > most) {
    throw UsageError(flag + "a " + std::to_string(dim) + "D estimate is anchored on " +
                     (fewest == most ? std::to_string(fewest)
                                     : std::to_string(fewest) + " or " + std::to_string(most)) +
                     " sensors (origin, x axis" + (dim >= 2 ? ", xy plane" : "") +
                     (dim == 3   ? "[, z > 0]"
                      : dim == 2 ? " at y > 0"
                                 : "") +
                     ")");
  }
  int* slots[] = {&frame->anchors.origin, &frame->anchors.axis, &frame->anchors.plane,
                  &frame->anchors.up};
  for (size_t k = 0; k < given.size(); ++k) {
    const auto it = std::find(names.begin(), names.end(), given[k]);
    if (it == names.end()) {
      throw UsageError(flag + "no sensor '" + ShownName(given[k]) + "' in the input" +
                       DidYouMean(given[k], names));
    }
    const int index = static_cast<int>(it - names.begin());
    for (size_t j = 0; j < k; ++j) {
      if (*slots[j] == index) throw UsageError(flag + "sensor '" + given[k] + "' is named twice");
    }
    *slots[k] = index;
  }
}

void PlanReference(const std::string& path, const std::vector<std::string>& names, int dim,
                   OutputFrame* frame) {
  const SensorPositions table = ReadPositionsCsv(path);
  if (table.positions.cols < dim) {
    throw InputError(path, 0, 0,
                     "the reference is " + std::to_string(table.positions.cols) +
                         "D and the estimate " + std::to_string(dim) +
                         "D: --frame align needs a reference of the estimate's dimensions or "
                         "more");
  }
  const int columns = table.positions.cols;  // a 2D estimate may go into a 3D frame
  frame->reference = Matrix(static_cast<int>(names.size()), columns);
  for (size_t r = 0; r < table.names.size(); ++r) {
    const auto it = std::find(names.begin(), names.end(), table.names[r]);
    if (it == names.end()) {
      throw InputError(path, table.lines[r], 1,
                       "sensor '" + ShownName(table.names[r]) + "' is not in the input" +
                           DidYouMean(table.names[r], names));
    }
    const int s = static_cast<int>(it - names.begin());
    frame->reference_rows.push_back(s);
    for (int c = 0; c < columns; ++c) {
      frame->reference(s, c) = table.positions(static_cast<int>(r), c);
    }
  }
  std::sort(frame->reference_rows.begin(), frame->reference_rows.end());
  // before the work: a reference that fixes no frame with every sensor fixes
  // none with the measured ones (the reference itself stands in for them)
  Matrix stand_in(frame->reference.rows, dim);
  for (int r = 0; r < stand_in.rows; ++r) {
    for (int c = 0; c < dim; ++c) stand_in(r, c) = frame->reference(r, c);
  }
  try {
    AlignToReference(stand_in, frame->reference, frame->reference_rows, false);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, 0, std::string("--frame: ") + e.what());
  }
}

bool AlignsToReference(const std::string& spec) {
  return spec == "truth" || spec.rfind("align:", 0) == 0;
}

bool Unmeasured(const std::vector<int>& unmeasured, int sensor) {
  return std::find(unmeasured.begin(), unmeasured.end(), sensor) != unmeasured.end();
}

std::string Anchor(const std::string& input, const OutputFrame& frame,
                   const std::vector<int>& unmeasured, Matrix* positions) {
  const int slots[] = {frame.anchors.origin, frame.anchors.axis, frame.anchors.plane,
                       frame.anchors.up};
  std::string sentence = "anchored: ";
  for (int k = 0; k < 4; ++k) {
    if (slots[k] < 0) continue;
    const std::string& name = frame.names[slots[k]];
    if (Unmeasured(unmeasured, slots[k])) {
      throw InputError(input, 0, 0,
                       "--frame: sensor '" + ShownName(name) +
                           "' was never measured, so it cannot anchor the frame");
    }
    sentence += (k ? ", " : "") + name + " " + kAnchorRoles[k];
  }
  try {
    *positions = AnchorPositions(*positions, frame.anchors);
  } catch (const std::invalid_argument& e) {
    throw InputError(input, 0, 0, std::string("--frame: ") + e.what() + " in the estimate");
  }
  if (positions->cols == 3 && frame.anchors.up < 0) {
    sentence +=
        "; z = x cross y, so a mirror image of the body is as likely (a fourth sensor "
        "fixes it)";
  } else if (positions->cols == 2 && frame.anchors.plane < 0) {
    sentence +=
        "; y is x turned by +90 degrees, so a mirror image of the body is as likely (a "
        "third sensor fixes it)";
  }
  return sentence;
}

std::string Align(const std::string& input, const OutputFrame& frame, const PositionsUnits& units,
                  const std::vector<int>& unmeasured, Matrix* positions) {
  std::vector<int> rows;
  for (int s : frame.reference_rows) {
    if (!Unmeasured(unmeasured, s)) rows.push_back(s);
  }
  FrameAlignment fit;
  try {
    fit = AlignToReference(*positions, frame.reference, rows, !units.metres);
  } catch (const std::invalid_argument& e) {
    throw InputError(
        frame.reference_path, 0, 0,
        std::string("--frame: ") + e.what() + " (of the sensors " + input + " measured)");
  }
  *positions = fit.positions;
  std::string sentence = "aligned to " + frame.reference_path + " by least squares over " +
                         std::to_string(rows.size()) + " sensors: rotation, translation" +
                         (fit.mirrored ? ", a mirror image" : "");
  if (!units.metres) {
    sentence += " and scale (" + FormatNumber(fit.scale, 6) + " m per unit of the estimate's " +
                units.name + ")";
  }
  return sentence + "; RMS residual " + FormatNumber(fit.rms_residual, 3) + " m";
}

}  // namespace

OutputFrame PlanOutputFrame(const std::string& spec, const std::string& truth,
                            const std::vector<std::string>& names, int dim) {
  const std::string flag = "option --frame " + spec + ": ";
  OutputFrame frame;
  frame.names = names;
  if (spec == "axes") return frame;
  if (spec.rfind("anchor:", 0) == 0) {
    frame.kind = OutputFrame::Kind::kAnchored;
    PlanAnchors(spec.substr(7), flag, names, dim, &frame);
    return frame;
  }
  if (AlignsToReference(spec)) {
    frame.kind = OutputFrame::Kind::kAligned;
    frame.reference_path = spec == "truth" ? truth : FrameReferencePath(spec);
    if (frame.reference_path.empty()) {
      throw UsageError(flag + (spec == "truth" ? "needs --truth" : "expected align:FILE"));
    }
    PlanReference(frame.reference_path, names, dim, &frame);
    return frame;
  }
  throw UsageError(
      flag + "must be axes, anchor:A,B[,C[,D]], align:FILE or truth" +
      DidYouMean(spec.substr(0, spec.find(':')), {"axes", "anchor", "align", "truth"}));
}

std::string FrameReferencePath(const std::string& spec) {
  return spec.rfind("align:", 0) == 0 ? spec.substr(6) : "";
}

PositionsUnits FramedUnits(const std::string& spec, const PositionsUnits& units) {
  if (AlignsToReference(spec) && !units.metres) return {"m", true};
  return units;
}

std::string ApplyOutputFrame(const OutputFrame& frame, const PositionsUnits& units,
                             const std::vector<int>& unmeasured, const std::string& input,
                             Matrix* positions, std::ostream& summary) {
  if (frame.kind == OutputFrame::Kind::kAxes) return "";
  const std::string sentence = frame.kind == OutputFrame::Kind::kAnchored
                                   ? Anchor(input, frame, unmeasured, positions)
                                   : Align(input, frame, units, unmeasured, positions);
  summary << "frame: " << sentence << "\n";
  return sentence;
}

}  // namespace bodyschema::cli
