// The mapper implementations, one file each. Internal: users go through
// CreateMapper (mapping.hpp).
#ifndef BODYSCHEMA_SRC_CORE_MAPPERS_HPP_
#define BODYSCHEMA_SRC_CORE_MAPPERS_HPP_

#include <memory>

#include "bodyschema/mapping.hpp"

namespace bodyschema::internal {

std::unique_ptr<Mapper> CreateClassicalMdsMapper();  // classical_mds_mapper.cpp
std::unique_ptr<Mapper> CreateLandmarkMdsMapper();   // classical_mds_mapper.cpp
std::unique_ptr<Mapper> CreateWeightedSmacofMapper();  // classical_mds_mapper.cpp

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_MAPPERS_HPP_
