// Isomap (Tenenbaum, de Silva and Langford 2000): a local-to-global
// embedding for cues that are sure of near pairs only (a signal similarity
// saturates for far ones; a taxel's neighbours are the only ones it is ever
// active with). docs/method.md, "The similarity map".
#ifndef BODYSCHEMA_ISOMAP_HPP_
#define BODYSCHEMA_ISOMAP_HPP_

#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

// The fixed graph's neighbours for `neighbours` (0: the fixed default)
// among `measured` sensors with a known pair: min(8, measured - 1) for 0,
// else min(neighbours, measured - 1).
int IsomapNeighbours(int neighbours, int measured);

// The graph for `neighbours` among the sensors with a known pair (m of them):
// - neighbours > 0: {min(neighbours, m - 1), either end};
// - 0 (the default): of the candidates {min(8, m - 1), either end}, then
//   mutual 4, 5, 6, 8, 10 and 12 where 4 k <= m (links to a quarter of the
//   sensors at most: among a few, a sparser graph only drops constraints,
//   and the residual variance rewards that; a candidate that gives the links
//   of an earlier one is skipped), the one whose Isomap layout in `dim` dimensions
//   leaves the least residual variance, 1 - r^2 between the geodesics and
//   the layout's distances (Tenenbaum, de Silva and Langford 2000; Samko,
//   Marshall and Rosin 2006), the first on ties. Above 512 such sensors it
//   is the landmark form's (de Silva and Tenenbaum 2003): paths from 128
//   sensors spread over the indices, the rest triangulated from them, and
//   the pairs of a landmark and a sensor. A few links between far
//   sensors (two taxels touched at once by two fingers) short-circuit the
//   geodesics and bend the layout; mutual links leave most of them out, and
//   the residual variance tells which graph kept none. docs/method.md,
//   "The neighbour graph".
// Throws std::invalid_argument if `neighbours` is negative, dim < 1 or the
// sizes disagree.
NeighbourGraph ChooseNeighbourGraph(const Dissimilarities& dissimilarities, int dim,
                                    int neighbours);

// Geodesic distances over `graph` (n x n, symmetric; +infinity between
// sensors no path joins, and for a sensor with no known pair):
// - the links NeighbourGraph describes;
// - groups the links leave apart are joined by their shortest known pairs
//   (a minimum spanning forest over the groups), as far as known pairs join
//   them;
// - then the shortest paths (Dijkstra from each sensor).
// Values are the dissimilarities' unit. Throws std::invalid_argument if
// `graph.neighbours` is negative or the sizes disagree.
Matrix GeodesicDistances(const Dissimilarities& dissimilarities, NeighbourGraph graph);

// Isomap: classical MDS (mds.hpp) of the geodesic distances of the sensors
// with a known pair; sensors that no known pair joins to the largest group
// are placed as if 1.5 times the largest geodesic away (their own layout
// kept, their place against the rest unknown). Sensors with no known pair sit
// at the origin (unmeasured_sensors); fewer than two others: kNotEnoughData.
// The first form takes the graph ChooseNeighbourGraph gives; the last the
// graph's geodesics (GeodesicDistances of these dissimilarities and graph)
// from a caller that needs them too, so they are found once.
MappingResult Isomap(const Dissimilarities& dissimilarities, int dim, int neighbours);
MappingResult Isomap(const Dissimilarities& dissimilarities, int dim, NeighbourGraph graph);
MappingResult Isomap(const Dissimilarities& dissimilarities, int dim, NeighbourGraph graph,
                     const Matrix& geodesic);

}  // namespace bodyschema

#endif  // BODYSCHEMA_ISOMAP_HPP_
