// The mapper factory and names.
#include "bodyschema/mapping.hpp"

#include <stdexcept>

#include "core/mappers.hpp"

namespace bodyschema {

bool ParseMapperKind(const std::string& name, MapperKind* kind) {
  const auto parsed = ParseEnum(kMapperKindNames, name);
  if (parsed) *kind = *parsed;
  return parsed.has_value();
}

std::string MapperKindName(MapperKind kind) { return EnumNameOf(kMapperKindNames, kind); }

std::unique_ptr<Mapper> CreateMapper(MapperKind kind, const MapperOptions& options) {
  switch (kind) {
    case MapperKind::kClassicalMds:
      return internal::CreateClassicalMdsMapper();
    case MapperKind::kLandmarkMds:
      return internal::CreateLandmarkMdsMapper();
    case MapperKind::kWeightedSmacof:
      return internal::CreateWeightedSmacofMapper();
    case MapperKind::kIsomap:
      return internal::CreateIsomapMapper(options.neighbours);
    case MapperKind::kMethodDefault:
      throw std::invalid_argument(
          "mapper 'default' is the estimator method's own: resolve it first (ResolvedMapper)");
  }
  throw std::invalid_argument("unknown mapper");
}

}  // namespace bodyschema
