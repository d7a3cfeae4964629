// The estimator's lag diagnostics stage (LagDiagnostics, estimator.hpp):
// how each update's lag search went, counted over the run.
#ifndef BODYSCHEMA_SRC_CORE_LAG_DIAGNOSTICS_HPP_
#define BODYSCHEMA_SRC_CORE_LAG_DIAGNOSTICS_HPP_

#include "bodyschema/estimator.hpp"
#include "bodyschema/lag_search.hpp"

namespace bodyschema::internal {

// Adds one update's lags, searched over [-max_lag, max_lag], to `counts`.
void CountLagDiagnostics(const LagSearchResult& lags, int max_lag, LagDiagnostics* counts);

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_LAG_DIAGNOSTICS_HPP_
