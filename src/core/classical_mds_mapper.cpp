// The paper's mapping: classical MDS of the dissimilarities, unknown pairs
// filled with the mean of the known ones; and landmark MDS, the same with
// classical MDS on landmarks only, for thousands of sensors; and weighted
// SMACOF, the robust method's.
#include "bodyschema/mds.hpp"
#include "bodyschema/smacof.hpp"
#include "core/mappers.hpp"

namespace bodyschema::internal {
namespace {

class ClassicalMdsMapper final : public Mapper {
 public:
  MapperKind kind() const override { return MapperKind::kClassicalMds; }
  MappingResult Map(const Dissimilarities& dissimilarities, int dim) override {
    return ClassicalMdsWithGaps(dissimilarities, dim);
  }
};

class LandmarkMdsMapper final : public Mapper {
 public:
  MapperKind kind() const override { return MapperKind::kLandmarkMds; }
  MappingResult Map(const Dissimilarities& dissimilarities, int dim) override {
    return LandmarkMdsWithGaps(dissimilarities, dim, kDefaultLandmarks);
  }
};

class WeightedSmacofMapper final : public Mapper {
 public:
  MapperKind kind() const override { return MapperKind::kWeightedSmacof; }
  MappingResult Map(const Dissimilarities& dissimilarities, int dim) override {
    return WeightedSmacof(dissimilarities, dim);
  }
};

}  // namespace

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
