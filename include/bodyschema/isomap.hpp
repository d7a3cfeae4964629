// Isomap (Tenenbaum, de Silva and Langford 2000): a local-to-global
// embedding for cues that are sure of near pairs only (a signal similarity
// saturates for far ones; a taxel's neighbours are the only ones it is ever
// active with). docs/method.md, "The similarity map".
#ifndef BODYSCHEMA_ISOMAP_HPP_
#define BODYSCHEMA_ISOMAP_HPP_

#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

// The neighbours used for `neighbours` (0: the default) among `measured`
// sensors with a known pair: min(8, measured - 1) for 0, else
// min(neighbours, measured - 1).
int IsomapNeighbours(int neighbours, int measured);

// Geodesic distances over the neighbour graph of the known pairs (n x n,
// symmetric; +infinity between sensors no path joins, and for a sensor with
// no known pair):
// - each sensor links to its k nearest known pairs (k = IsomapNeighbours;
//   ties to the lower index), and a link is kept if either end chose it;
// - groups the links leave apart are joined by their shortest known pairs
//   (a minimum spanning forest over the groups), as far as known pairs join
//   them;
// - then the shortest paths (Dijkstra from each sensor).
// Values are the dissimilarities' unit. Throws std::invalid_argument if
// `neighbours` is negative or the sizes disagree.
Matrix GeodesicDistances(const Dissimilarities& dissimilarities, int neighbours);

// Isomap: classical MDS (mds.hpp) of the geodesic distances of the sensors
// with a known pair; sensors that no known pair joins to the largest group
// are placed as if 1.5 times the largest geodesic away (their own layout
// kept, their place against the rest unknown). Sensors with no known pair sit
// at the origin (unmeasured_sensors); fewer than two others: kNotEnoughData.
MappingResult Isomap(const Dissimilarities& dissimilarities, int dim, int neighbours);

}  // namespace bodyschema

#endif  // BODYSCHEMA_ISOMAP_HPP_
