// libFuzzer target: the recording reader. Anything may come in; what goes
// out is a recording or an InputError, never a crash, a hang or another
// exception.
#include <cstdint>
#include <sstream>
#include <string>

#include "bodyschema/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const bodyschema::Recording recording = bodyschema::ReadRecordingCsv(in, "fuzz.csv");
    if (recording.num_samples() < 1 || recording.num_sensors() < 1) __builtin_trap();
    for (double v : recording.samples) {
      if (!(v == v) || v - v != 0.0) __builtin_trap();  // NaN or infinite slipped through
    }
  } catch (const bodyschema::InputError&) {
  }
  return 0;
}
