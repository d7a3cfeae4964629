// libFuzzer target: the positions reader and the matching against a
// recording's names.
#include <cstdint>
#include <sstream>
#include <string>

#include "bodyschema/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const bodyschema::SensorPositions table = bodyschema::ReadPositionsCsv(in, "fuzz.csv");
    if (table.positions.rows != static_cast<int>(table.names.size())) __builtin_trap();
    bodyschema::MatchPositions(table, {"a", "b", "c"}, "fuzz.csv");
  } catch (const bodyschema::InputError&) {
  }
  return 0;
}
