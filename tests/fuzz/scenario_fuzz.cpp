// libFuzzer target: the scenario loader (JSON, keys, ranges, behaviours),
// without building the MuJoCo model.
#include <cstdint>
#include <string>

#include "bodyschema/sim.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    bodyschema::ParseScenarioText(std::string(reinterpret_cast<const char*>(data), size),
                                  "fuzz/scenario.json");
  } catch (const bodyschema::InputError&) {
  }
  return 0;
}
