// The mappers: the paper's classical MDS of the dissimilarities, unknown
// pairs filled with the mean of the known ones; landmark MDS, the same with
// classical MDS on landmarks only, for thousands of sensors; weighted
// SMACOF, the robust method's, and its sparse form for candidate pairs; Isomap, the similarity
// map's; nonmetric SMACOF of one cue (the fused method fits its cues itself, a line each).
#include "core/mappers.hpp"

#include "bodyschema/cue_fusion.hpp"
#include "bodyschema/isomap.hpp"
#include "bodyschema/mds.hpp"
#include "bodyschema/smacof.hpp"

namespace bodyschema::internal {
namespace {

class ClassicalMdsMapper final : public Mapper {
 public:
  MapperKind kind() const override { return MapperKind::kClassicalMds; }
  MappingResult Map(const Dissimilarities& dissimilarities, int dim) const override {
    return ClassicalMdsWithGaps(dissimilarities, dim);
  }
};

class LandmarkMdsMapper final : public Mapper {
 public:
  MapperKind kind() const override { return MapperKind::kLandmarkMds; }
  MappingResult Map(const Dissimilarities& dissimilarities, int dim) const override {
    return LandmarkMdsWithGaps(dissimilarities, dim, kDefaultLandmarks);
  }
};

class WeightedSmacofMapper final : public Mapper {
 public:
  MapperKind kind() const override { return MapperKind::kWeightedSmacof; }
  MappingResult Map(const Dissimilarities& dissimilarities, int dim) const override {
    return WeightedSmacof(dissimilarities, dim);
  }
};

class IsomapMapper final : public Mapper {
 public:
  explicit IsomapMapper(int neighbours) : neighbours_(neighbours) {}
  MapperKind kind() const override { return MapperKind::kIsomap; }
  MappingResult Map(const Dissimilarities& dissimilarities, int dim) const override {
    return Isomap(dissimilarities, dim, neighbours_);
  }

 private:
  int neighbours_;
};

// The known pairs as a list, each once (i < j), with their weights.
class SparseSmacofMapper final : public Mapper {
 public:
  MapperKind kind() const override { return MapperKind::kSparseSmacof; }
  MappingResult Map(const Dissimilarities& dissimilarities, int dim) const override {
    const int n = dissimilarities.num_sensors;
    SparseDissimilarities pairs{n, {}};
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (!dissimilarities.is_known(i, j)) continue;
        const size_t ij = static_cast<size_t>(i) * n + j;
        pairs.pairs.push_back({i, j, dissimilarities.values(i, j), dissimilarities.weights[ij]});
      }
    }
    return SparseWeightedSmacof(pairs, dim);
  }
};

// One cue: from the metric fit's layout (weighted SMACOF), then nonmetric,
// in the dissimilarities' unit.
class NonmetricSmacofMapper final : public Mapper {
 public:
  MapperKind kind() const override { return MapperKind::kNonmetricSmacof; }
  MappingResult Map(const Dissimilarities& dissimilarities, int dim) const override {
    const MappingResult start = WeightedSmacof(dissimilarities, dim);
    if (start.status != MappingStatus::kOk) return start;
    MappingResult result = FuseCues({&dissimilarities, 1}, start.positions, dim);
    if (result.status == MappingStatus::kOk) ScaleToFit(dissimilarities, &result.positions);
    return result;
  }
};

}  // namespace

std::unique_ptr<Mapper> CreateNonmetricSmacofMapper() {
  return std::make_unique<NonmetricSmacofMapper>();
}

std::unique_ptr<Mapper> CreateIsomapMapper(int neighbours) {
  return std::make_unique<IsomapMapper>(neighbours);
}

std::unique_ptr<Mapper> CreateSparseSmacofMapper() {
  return std::make_unique<SparseSmacofMapper>();
}

std::unique_ptr<Mapper> CreateWeightedSmacofMapper() {
  return std::make_unique<WeightedSmacofMapper>();
}

std::unique_ptr<Mapper> CreateClassicalMdsMapper() {
  return std::make_unique<ClassicalMdsMapper>();
}

std::unique_ptr<Mapper> CreateLandmarkMdsMapper() {
  return std::make_unique<LandmarkMdsMapper>();
}

}  // namespace bodyschema::internal
