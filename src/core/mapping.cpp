// The mapper factory and names.
#include "bodyschema/mapping.hpp"

#include <cmath>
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
    case MapperKind::kNonmetricSmacof:
      return internal::CreateNonmetricSmacofMapper();
    case MapperKind::kSparseSmacof:
      return internal::CreateSparseSmacofMapper();
    case MapperKind::kMethodDefault:
      throw std::invalid_argument(
          "mapper 'default' is the estimator method's own: resolve it first (ResolvedMapper)");
  }
  throw std::invalid_argument("unknown mapper");
}

double MapStress(const Dissimilarities& dissimilarities, const Matrix& positions) {
  const int n = dissimilarities.num_sensors;
  if (positions.rows != n || dissimilarities.values.rows != n ||
      dissimilarities.known.size() != static_cast<size_t>(n) * n) {
    throw std::invalid_argument("MapStress: the positions and the dissimilarities disagree in size");
  }
  double misfit = 0.0, total = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!dissimilarities.is_known(i, j)) continue;
      double squared = 0.0;
      for (int c = 0; c < positions.cols; ++c) {
        const double d = positions(i, c) - positions(j, c);
        squared += d * d;
      }
      const double target = dissimilarities.values(i, j);
      misfit += (std::sqrt(squared) - target) * (std::sqrt(squared) - target);
      total += target * target;
    }
  }
  return total > 0.0 ? std::sqrt(misfit / total) : 0.0;
}

}  // namespace bodyschema
