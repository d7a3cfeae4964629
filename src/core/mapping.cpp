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
  return false;
}

std::string MapperKindName(MapperKind kind) {
  switch (kind) {
    case MapperKind::kClassicalMds:
      return "classical-mds";
  }
  return "unknown";
}

std::unique_ptr<Mapper> CreateMapper(MapperKind kind) {
  switch (kind) {
    case MapperKind::kClassicalMds:
      return internal::CreateClassicalMdsMapper();
  }
  throw std::invalid_argument("unknown mapper");
}

}  // namespace bodyschema
