// The mappers: the paper's classical MDS of the dissimilarities, unknown
// pairs filled with the mean of the known ones; landmark MDS, the same with
// classical MDS on landmarks only, for thousands of sensors; weighted
// SMACOF, the robust method's; Isomap, the similarity map's; nonmetric
// SMACOF, the fused method's (fed one cue here, every cue by the method).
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
