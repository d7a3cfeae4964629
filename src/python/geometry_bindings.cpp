// The geometry of the Python module: the error measures (eq. 8, Procrustes),
// the frames (frames.hpp), the known-distance scale and the export formats
// (positions_formats.hpp) and the body parts (body_parts.hpp), bound by
// BindGeometry.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bodyschema/body_parts.hpp"
#include "bodyschema/error_measures.hpp"
#include "bodyschema/frames.hpp"
#include "bodyschema/output_file.hpp"
#include "bodyschema/positions_formats.hpp"
#include "python/conversions.hpp"

namespace bodyschema::python {

namespace {

void BindErrorMeasures(py::module_& m) {
  m.def(
      "relative_error",
      [](const Array& truth, const Array& estimate) {
        return RelativeError(ToMatrix(truth, "truth"), ToMatrix(estimate, "estimate"));
      },
      py::arg("truth"), py::arg("estimate"),
      "e_r of the paper's eq. 8 (mirror-resolved): both n x d, d in 1..3.");
  m.def(
      "procrustes_error",
      [](const Array& truth, const Array& estimate) {
        return ProcrustesError(ToMatrix(truth, "truth"), ToMatrix(estimate, "estimate"));
      },
      py::arg("truth"), py::arg("estimate"),
      "RMS distance after the best similarity transform, the truth at unit RMS radius: 0 is "
      "perfect, 1 a collapsed estimate.");
  m.def(
      "align",
      [](const Array& truth, const Array& estimate) {
        const ProcrustesAlignment a =
            AlignProcrustes(ToMatrix(truth, "truth"), ToMatrix(estimate, "estimate"));
        return py::make_tuple(ToNumpy(a.aligned), a.error);
      },
      py::arg("truth"), py::arg("estimate"),
      "(aligned, error): the estimate moved onto the truth (its frame and units) by the best "
      "similarity transform, and the Procrustes error.");
  m.def(
      "truth_for_estimate",
      [](const Array& truth, int dim) {
        return ToNumpy(TruthForEstimate(ToMatrix(truth, "truth"), dim));
      },
      py::arg("truth"), py::arg("dim"),
      "The truth reduced to `dim` dimensions as `estimate --truth` compares it.");
}

void BindFrames(py::module_& m) {
  m.def(
      "anchor_frame",
      [](const Array& positions, int origin, int axis, std::optional<int> plane,
         std::optional<int> up) {
        const FrameAnchors anchors{origin, axis, plane.value_or(-1), up.value_or(-1)};
        return ToNumpy(AnchorPositions(ToMatrix(positions, "positions"), anchors));
      },
      py::arg("positions"), py::arg("origin"), py::arg("axis"), py::arg("plane") = py::none(),
      py::arg("up") = py::none(),
      "The positions (n x d) moved rigidly so that row `origin` is at 0, row `axis` on +x, "
      "row `plane` in the xy plane at y > 0 (2D: optional, it fixes the mirror image; 3D: "
      "required) and row `up` at z > 0 (3D, optional: it fixes the mirror image); the units "
      "kept. As `estimate --frame anchor:A,B,C,D`. ValueError when the rows fix no frame.");
  m.def(
      "align_to_reference",
      [](const Array& positions, const Array& reference, std::optional<std::vector<int>> rows,
         bool fit_scale) {
        const Matrix p = ToMatrix(positions, "positions");
        std::vector<int> used;
        if (rows) {
          used = *rows;
        } else {
          for (int r = 0; r < p.rows; ++r) used.push_back(r);
        }
        const FrameAlignment fit =
            AlignToReference(p, ToMatrix(reference, "reference"), used, fit_scale);
        py::dict d;
        d["positions"] = ToNumpy(fit.positions);
        d["scale"] = fit.scale;
        d["mirrored"] = fit.mirrored;
        d["rms_residual"] = fit.rms_residual;
        return d;
      },
      py::arg("positions"), py::arg("reference"), py::arg("rows") = py::none(),
      py::arg("fit_scale") = false,
      "The positions (n x d) moved by the rotation (a mirror image allowed) and translation, "
      "and with fit_scale the scale, that bring their `rows` (default: all) closest in least "
      "squares to the same rows of `reference` (n x d or more columns: a 2D estimate goes "
      "into a 3D frame): a dict of positions, scale, mirrored and rms_residual (the "
      "reference's units). As `estimate --frame align:FILE`. ValueError when the rows fix no "
      "frame.");
}

void BindExports(py::module_& m) {
  m.def(
      "known_distance_scale",
      [](const Array& positions, int a, int b, double distance) {
        return KnownDistanceScale(ToMatrix(positions, "positions"), a, b, distance);
      },
      py::arg("positions"), py::arg("a"), py::arg("b"), py::arg("distance"),
      "The factor that puts rows a and b of the positions `distance` apart (multiply the "
      "positions by it): `estimate --known-distance A,B,D`'s scale.");
  m.def(
      "write_positions",
      [](const std::string& path, const std::vector<std::string>& names, const Array& positions,
         const std::optional<std::string>& format, const std::string& units,
         const std::string& parent_frame, const std::string& frame) {
        PositionsDocument document;
        document.names = names;
        document.positions = ToMatrix(positions, "positions");
        if (static_cast<int>(names.size()) != document.positions.rows) {
          throw py::value_error("names: " + std::to_string(names.size()) + " names for " +
                                std::to_string(document.positions.rows) + " rows of positions");
        }
        document.units = {units, units == "m"};
        document.parent_frame = parent_frame;
        document.frame = frame;
        const std::optional<PositionsFormat> by_path = PositionsFormatForPath(path);
        if (!format && !by_path) {
          throw py::value_error("path " + path +
                                ": no format for its extension (.csv, .json, "
                                ".yaml, .urdf, .cfg); give format");
        }
        const PositionsFormat chosen =
            format ? ParseKeyword(kPositionsFormatNames, "format", *format) : *by_path;
        std::ostringstream text;
        WritePositions(text, chosen, document);
        WriteFileAtomically(path, text.str());
      },
      py::arg("path"), py::arg("names"), py::arg("positions"), py::kw_only(),
      py::arg("format") = py::none(), py::arg("units") = "TDOA samples",
      py::arg("parent_frame") = "base_link", py::arg("frame") = "",
      "Writes positions as `estimate -o` does, the format by the extension unless given (csv, "
      "json, yaml, urdf, odas). `units` \"m\" means metres (URDF and ODAS need them); "
      "`frame` is the sentence the header states (\"\": the estimate's own).");
}

void BindBodyParts(py::module_& m) {
  m.def(
      "body_parts",
      [](const Array& spread, int num_parts, double silhouette_needed,
         std::optional<Array> signal_correlation) {
        PartEvidence evidence{ToMatrix(spread, "spread"), silhouette_needed, {}};
        if (signal_correlation) {
          evidence.signal_correlation = ToMatrix(*signal_correlation, "signal_correlation");
        }
        const BodyParts parts = signal_correlation
                                    ? FindBodyParts(evidence, num_parts)
                                    : FindBodyParts(evidence.spread, num_parts, silhouette_needed);
        py::dict d;
        d["num_parts"] = parts.num_parts;
        py::array_t<int> labels(static_cast<py::ssize_t>(parts.part.size()));
        std::copy(parts.part.begin(), parts.part.end(), labels.mutable_data());
        d["part"] = labels;
        d["silhouette"] = parts.silhouette;
        d["silhouettes"] = parts.silhouettes;
        d["by_cuts"] = parts.by_cuts;
        d["link_share"] = parts.link_share;
        d["cuts"] = parts.cuts;
        d["refused_cut"] = parts.refused_cut;
        return d;
      },
      py::arg("spread"), py::arg("num_parts") = 0, py::arg("silhouette_needed") = kPartSilhouette,
      py::kw_only(), py::arg("signal_correlation") = py::none(),
      "Body parts from a snapshot's part_spread (n x n) and its part_silhouette_needed (or "
      "its lag_spread, needing 0.35): a dict of num_parts, part (1..K per sensor, numbered in "
      "the order of their first sensor), silhouette and silhouettes (of each split tried, k = "
      "2.. parts; None where a part would be one sensor). num_parts 0 chooses the fewest parts "
      "whose split reaches silhouette_needed, more only if they score 0.1 higher "
      "(docs/method.md, \"Body parts\"). With signal_correlation (a snapshot's "
      "part_signal_correlation) the partial correlations are cut first, as estimate --parts "
      "does: by_cuts says whether they decided, link_share, cuts (each cut made) and "
      "refused_cut (the best refused, or None) what they found. Raises ValueError on a bad "
      "matrix, count or threshold.");
}

}  // namespace

void BindGeometry(py::module_& m) {
  BindErrorMeasures(m);
  BindBodyParts(m);
  BindFrames(m);
  BindExports(m);
}

}  // namespace bodyschema::python
