// Umbrella header: the whole public API of bodyschema.
#ifndef BODYSCHEMA_BODYSCHEMA_HPP_
#define BODYSCHEMA_BODYSCHEMA_HPP_

#include "bodyschema/error_measures.hpp"
#include "bodyschema/estimator.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/lag_search.hpp"
#include "bodyschema/matrix.hpp"
#include "bodyschema/mds.hpp"

#endif  // BODYSCHEMA_BODYSCHEMA_HPP_
