// Umbrella header: the core's and io's public API (the simulator's is
// bodyschema/sim.hpp, in bodyschema::sim when it was built).
#ifndef BODYSCHEMA_BODYSCHEMA_HPP_
#define BODYSCHEMA_BODYSCHEMA_HPP_

#include "bodyschema/arrivals.hpp"
#include "bodyschema/body_parts.hpp"
#include "bodyschema/error.hpp"
#include "bodyschema/error_measures.hpp"
#include "bodyschema/estimator.hpp"
#include "bodyschema/evaluation.hpp"
#include "bodyschema/far_field.hpp"
#include "bodyschema/format.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/lag_search.hpp"
#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"
#include "bodyschema/mds.hpp"
#include "bodyschema/point_source.hpp"
#include "bodyschema/positions_formats.hpp"
#include "bodyschema/smacof.hpp"

#endif  // BODYSCHEMA_BODYSCHEMA_HPP_
