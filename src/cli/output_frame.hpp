// estimate --frame: the frame of the positions written (-o, the summary;
// body parts keep a frame each). The history and the pictures stay in the
// estimate's own frame.
#ifndef BODYSCHEMA_SRC_CLI_OUTPUT_FRAME_HPP_
#define BODYSCHEMA_SRC_CLI_OUTPUT_FRAME_HPP_

#include <ostream>
#include <string>
#include <vector>

#include "bodyschema/frames.hpp"
#include "bodyschema/matrix.hpp"
#include "bodyschema/positions_formats.hpp"

namespace bodyschema::cli {

// --frame, checked against the input's sensors before the work.
struct OutputFrame {
  enum class Kind { kAxes, kAnchored, kAligned };
  Kind kind = Kind::kAxes;
  FrameAnchors anchors;             // kAnchored: sensor indices
  std::string reference_path;       // kAligned: the reference file (or --truth's)
  Matrix reference;                 // kAligned: a row per input sensor (0 where absent)
  std::vector<int> reference_rows;  // kAligned: the input's sensors the file has
  std::vector<std::string> names;   // the input's sensors
};

// Parses `spec`: "axes", "anchor:A,B[,C[,D]]" (sensor names; 1D two, 2D two
// or three, 3D three or four) or "align:FILE" / "truth" (a positions CSV of
// some of the input's sensors, in metres, with `dim` coordinates or more: a
// 2D estimate goes into a 3D frame). Throws UsageError naming --frame, or
// InputError naming the reference file.
OutputFrame PlanOutputFrame(const std::string& spec, const std::string& truth,
                            const std::vector<std::string>& names, int dim);

// The file --frame `spec` names ("align:FILE"), "" for the other forms
// (`truth` aligns to --truth's file): an input no output may overwrite.
std::string FrameReferencePath(const std::string& spec);

// The units the positions will be in under --frame `spec` (known before the
// input is read): an alignment of positions that are not in metres fits a
// scale too, and gives metres.
PositionsUnits FramedUnits(const std::string& spec, const PositionsUnits& units);

// Moves `positions` (in `units`, the estimate's before the frame) into the
// frame; returns the sentence that states it in the outputs ("" for the
// estimate's own frame), and writes it to `summary` as "frame: ...". Sensors
// in `unmeasured` cannot anchor and are left out of an alignment. Throws
// InputError naming `input` when the measured anchors or reference sensors
// fix no frame.
std::string ApplyOutputFrame(const OutputFrame& frame, const PositionsUnits& units,
                             const std::vector<int>& unmeasured, const std::string& input,
                             Matrix* positions, std::ostream& summary);

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_OUTPUT_FRAME_HPP_
