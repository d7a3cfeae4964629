// libFuzzer target: the state file parser, and resuming an estimator from
// what it accepts.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "bodyschema/error.hpp"
#include "bodyschema/state_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const bodyschema::SavedState saved = bodyschema::ParseState(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz.bin");
    // small states only: a valid header may ask for a huge ring
    if (saved.state.ring.size() < 100000) bodyschema::TdoaEstimator estimator(saved.state);
  } catch (const bodyschema::InputError&) {
  } catch (const std::invalid_argument&) {  // an inconsistent state, refused by the estimator
  }
  return 0;
}
