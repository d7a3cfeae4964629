// The mapper factory and names.
#include "bodyschema/mapping.hpp"

#include <stdexcept>

#include "core/mappers.hpp"

namespace bodyschema {

bool ParseMapperKind(const std::string& name, MapperKind* kind) {
  if (name == "classical-mds") {
    *kind = MapperKind::kClassicalMds;
    return true;
  }
  if (name == "landmark-mds") {
    *kind = MapperKind::kLandmarkMds;
    return true;
  }
  if (name == "weighted-smacof") {
    *kind = MapperKind::kWeightedSmacof;
    return true;
  }
  return false;
}

std::string MapperKindName(MapperKind kind) {
  switch (kind) {
    case MapperKind::kClassicalMds:
      return "classical-mds";
    case MapperKind::kLandmarkMds:
      return "landmark-mds";
    case MapperKind::kWeightedSmacof:
      return "weighted-smacof";
  }
  return "unknown";
}

std::unique_ptr<Mapper> CreateMapper(MapperKind kind) {
  switch (kind) {
    case MapperKind::kClassicalMds:
      return internal::CreateClassicalMdsMapper();
    case MapperKind::kLandmarkMds:
      return internal::CreateLandmarkMdsMapper();
    case MapperKind::kWeightedSmacof:
      return internal::CreateWeightedSmacofMapper();
  }
  throw std::invalid_argument("unknown mapper");
}

}  // namespace bodyschema
