// The summary's body parts: how they were found, and a line per part.
#include <ostream>
#include <string>
#include <vector>

#include "bodyschema/body_parts.hpp"
#include "bodyschema/format.hpp"
#include "cli/estimate_summary.hpp"

namespace bodyschema::cli {

// "body parts: 2 (...)" and a line per part; against the truth's bodies, the
// adjusted Rand index.
void PrintParts(std::ostream& summary, const std::vector<std::string>& names,
                const BodyParts& parts, bool fixed, const std::vector<std::string>& truth_bodies) {
  summary << "body parts: " << parts.num_parts;
  // what the partial correlations' cuts said, then the spreads' silhouettes
  std::string cuts;
  if (parts.cut_tried) {
    cuts = "the signals' partial correlations: links share " + FormatNumber(parts.link_share, 3);
    if (parts.link_share < kPartLinkShare) {
      cuts += ", below " + FormatNumber(kPartLinkShare) + " (local links: no cuts)";
    } else {
      for (size_t k = 0; k < parts.cuts.size(); ++k) {
        cuts += (k ? ", " : ", cut at normalized cuts ") + FormatNumber(parts.cuts[k], 3);
      }
      if (parts.refused_cut) {
        cuts += (parts.cuts.empty() ? ", the best cut " : ", the next best ") +
                FormatNumber(*parts.refused_cut, 3);
      }
      if (!fixed) cuts += "; a cut needs below " + FormatNumber(kPartCutNeeded);
    }
  }
  if (fixed) {
    summary << " (--num-parts" << (parts.by_cuts ? ", " + cuts : std::string()) << ")";
  } else if (parts.by_cuts) {
    summary << " (" << cuts << ")";
  } else {
    summary << " (" << (cuts.empty() ? "" : cuts + "; then ")
            << "chosen by the mean silhouette of each split of the correlation spreads: ";
    for (size_t k = 0; k < parts.silhouettes.size(); ++k) {
      const std::optional<double>& s = parts.silhouettes[k];
      summary << (k ? ", " : "") << k + 2 << " parts "
              << (s ? FormatNumber(*s, 3) : std::string("(a part of one sensor)"));
    }
    if (parts.silhouettes.empty()) summary << "too few sensors to split";
    summary << "; a split needs " << FormatNumber(parts.silhouette_needed) << ", more parts "
            << FormatNumber(kPartSilhouetteGain) << " above fewer)";
  }
  summary << "\n";
  for (int p = 1; p <= parts.num_parts; ++p) {
    summary << "  part " << p << ":";
    for (size_t i = 0; i < names.size(); ++i) {
      if (parts.part[i] == p) summary << ' ' << names[i];
    }
    summary << "\n";
  }
  if (!truth_bodies.empty()) {
    summary << "parts against the truth's bodies: adjusted Rand index "
            << FormatNumber(AdjustedRandIndex(parts.part, NumberedLabels(truth_bodies)), 3) << "\n";
  }
}

}  // namespace bodyschema::cli
