// Checks that each way of corrupting a saved estimator state is refused by
// TdoaEstimator(state) with a message naming what is wrong.
#ifndef BODYSCHEMA_TESTS_SUPPORT_REFUSED_STATES_HPP_
#define BODYSCHEMA_TESTS_SUPPORT_REFUSED_STATES_HPP_

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "bodyschema/estimator.hpp"

namespace bodyschema::testing {

struct StateCorruption {
  const char* what;  // a word the refusal must contain
  void (*corrupt)(EstimatorState&);
};

inline void ExpectEachRefused(const EstimatorState& saved,
                              const std::vector<StateCorruption>& corruptions) {
  for (const StateCorruption& c : corruptions) {
    EstimatorState broken = saved;
    c.corrupt(broken);
    try {
      TdoaEstimator estimator(broken);
      ADD_FAILURE() << "accepted a state with bad " << c.what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
    }
  }
}

}  // namespace bodyschema::testing

#endif  // BODYSCHEMA_TESTS_SUPPORT_REFUSED_STATES_HPP_
