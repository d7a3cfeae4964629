// The mapping stage: from pairwise dissimilarities to sensor positions.
//
// The estimator turns its averaged TDOAs into Dissimilarities (one step),
// then hands them to a Mapper chosen by EstimatorOptions::mapper (the next).
// A new mapper (weighted, robust) is one new implementation of Mapper plus
// an entry in MapperKind and CreateMapper.
#ifndef BODYSCHEMA_MAPPING_HPP_
#define BODYSCHEMA_MAPPING_HPP_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bodyschema/enum_table.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

// What the mapping stage gets: n x n, symmetric, zero diagonal.
struct Dissimilarities {
  int num_sensors = 0;
  // D_ij, TDOA samples; 0 where the pair is unknown
  Matrix values;
  // the evidence behind D_ij: updates in which either ordered pair was
  // measured (valid_count_ij + valid_count_ji); 0 where unknown
  std::vector<double> weights;
  // 1 where D_ij is known (at least one ordered pair measured), else 0
  std::vector<uint8_t> known;

  bool is_known(int i, int j) const {
    return known[static_cast<size_t>(i) * num_sensors + j] != 0;
  }
};

enum class MappingStatus {
  kOk,               // positions for every sensor that has a known pair
  kNotEnoughData,    // fewer than two sensors have a known pair: all at the origin
  kFailed,           // numerical failure (e.g. the eigen-solver did not converge)
};

// The statuses' names, as Python's snapshots and messages give them.
inline constexpr EnumName<MappingStatus> kMappingStatusNames[] = {
    {MappingStatus::kOk, "ok"},
    {MappingStatus::kNotEnoughData, "not enough data"},
    {MappingStatus::kFailed, "failed"}};
inline std::string MappingStatusName(MappingStatus status) {
  return EnumNameOf(kMappingStatusNames, status);
}

// Kruskal's stress-1 of a map against its dissimilarities, over the known
// pairs: sqrt(sum (|x_i - x_j| - D_ij)^2 / sum D_ij^2), 0 for a perfect fit
// (positions n x dim in D's units, as the mappers give them). 0 when no
// known pair has D_ij > 0. std::invalid_argument for mismatched sizes.
double MapStress(const Dissimilarities& dissimilarities, const Matrix& positions);

// Which links Isomap's neighbour graph keeps (isomap.hpp): each sensor
// chooses its `neighbours` nearest known pairs (ties to the lower index),
// and a link is kept if either end chose it, or, `mutual`, only if both did.
struct NeighbourGraph {
  int neighbours = 8;
  bool mutual = false;
  bool operator==(const NeighbourGraph&) const = default;
};

// Positions and how they came about. Never silently zero: a failure says so.
struct MappingResult {
  MappingStatus status = MappingStatus::kOk;
  std::string message;  // one sentence when status != kOk, else empty
  Matrix positions;     // n x dim, centred on the origin; zeros unless kOk
  // sensors with no known pair at all: at the origin (the centroid of the
  // others) in `positions`
  std::vector<int> unmeasured_sensors;
  // the graph Isomap's geodesics took (Isomap, and the fused method's
  // mapping); empty for the other mappers
  std::optional<NeighbourGraph> neighbour_graph;
};

enum class MapperKind {
  kClassicalMds,  // classical (Torgerson) MDS, unknown pairs filled (mds.hpp)
  kLandmarkMds,   // landmark MDS for thousands of sensors (mds.hpp, LandmarkMds)
  // weighted SMACOF of the known pairs, unknown ones left out (smacof.hpp):
  // the robust method's
  kWeightedSmacof,
  // Isomap: classical MDS of shortest paths through each sensor's nearest
  // known pairs (isomap.hpp): for cues that are only sure of near pairs
  kIsomap,
  // nonmetric SMACOF (Kruskal 1964): fits distances to a monotone curve of
  // the dissimilarities, not to their values (cue_fusion.hpp): for cues that
  // grow with distance at an unknown rate; the fused method's, fed every cue
  kNonmetricSmacof,
  // weighted SMACOF of the known pairs as a list (SparseWeightedSmacof,
  // smacof.hpp): O(pairs) per iteration, no n x n matrix; the paper's and the
  // robust method's with candidate pairs (EstimatorOptions::nearest_pairs)
  kSparseSmacof,
  // the estimator's method's own (DefaultMapper in estimator.hpp): what
  // EstimatorOptions asks for unless told otherwise; no mapper of its own
  kMethodDefault,
};

// The mappers' names (enum_table.hpp).
inline constexpr EnumName<MapperKind> kMapperKindNames[] = {
    {MapperKind::kMethodDefault, "default"},
    {MapperKind::kClassicalMds, "classical-mds"},
    {MapperKind::kLandmarkMds, "landmark-mds"},
    {MapperKind::kWeightedSmacof, "weighted-smacof"},
    {MapperKind::kSparseSmacof, "sparse-smacof"},
    {MapperKind::kIsomap, "isomap"},
    {MapperKind::kNonmetricSmacof, "nonmetric-smacof"}};
// Parses a name of the table; returns false for anything else.
bool ParseMapperKind(const std::string& name, MapperKind* kind);
std::string MapperKindName(MapperKind kind);

// One mapping algorithm: a function of the dissimilarities alone (no state
// between calls), so one object may map from several threads at once.
class Mapper {
 public:
  virtual ~Mapper() = default;
  virtual MapperKind kind() const = 0;
  // Positions in `dim` (1..3) dimensions for `dissimilarities`.
  virtual MappingResult Map(const Dissimilarities& dissimilarities, int dim) const = 0;
};

// What some mappers take besides the dissimilarities.
struct MapperOptions {
  // Isomap's nearest neighbours per sensor, linked if either end chose
  // them; 0 = the graph the data choose (isomap.hpp, ChooseNeighbourGraph)
  int neighbours = 0;
};

// Throws std::invalid_argument for kMethodDefault, which names no mapper.
std::unique_ptr<Mapper> CreateMapper(MapperKind kind, const MapperOptions& options = {});

}  // namespace bodyschema

#endif  // BODYSCHEMA_MAPPING_HPP_
