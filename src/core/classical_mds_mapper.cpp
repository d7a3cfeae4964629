// The paper's mapping: classical MDS of the dissimilarities, unknown pairs
// filled with the mean of the known ones.
#include "bodyschema/mds.hpp"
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

}  // namespace

std::unique_ptr<Mapper> CreateClassicalMdsMapper() {
  return std::make_unique<ClassicalMdsMapper>();
}

}  // namespace bodyschema::internal
