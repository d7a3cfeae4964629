// The mapper implementations (mappers.cpp), each a call to its algorithm. Internal: users go through
// CreateMapper (mapping.hpp).
#ifndef BODYSCHEMA_SRC_CORE_MAPPERS_HPP_
#define BODYSCHEMA_SRC_CORE_MAPPERS_HPP_

#include <memory>

#include "bodyschema/mapping.hpp"

namespace bodyschema::internal {

// mappers.cpp
std::unique_ptr<Mapper> CreateClassicalMdsMapper();
std::unique_ptr<Mapper> CreateLandmarkMdsMapper();
std::unique_ptr<Mapper> CreateWeightedSmacofMapper();
std::unique_ptr<Mapper> CreateSparseSmacofMapper();
std::unique_ptr<Mapper> CreateIsomapMapper(int neighbours);
std::unique_ptr<Mapper> CreateNonmetricSmacofMapper();

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_MAPPERS_HPP_
