// libFuzzer target: the arrival-time reader, then both estimates of what it
// accepted. Anything may come in; what goes out is an InputError or finite
// positions (or a mapping status that says why there are none), never a
// crash, a hang, another exception or a NaN.
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

#include "bodyschema/arrivals.hpp"
#include "bodyschema/far_field.hpp"
#include "bodyschema/io.hpp"

namespace {

void CheckFinite(const bodyschema::Matrix& m) {
  for (double v : m.data) {
    if (!std::isfinite(v)) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    bodyschema::ArrivalReader reader(in, "fuzz.csv");
    const int n = reader.num_sensors();
    if (n < 2) __builtin_trap();
    bodyschema::ArrivalEstimator estimator(n, 2, bodyschema::ArrivalStatistic::kAuto);
    std::vector<double> times, all;
    while (reader.Next(&times)) {
      for (double t : times) {
        if (std::isinf(t)) __builtin_trap();  // the reader lets only numbers and gaps through
      }
      estimator.AddEvent(times);
      all.insert(all.end(), times.begin(), times.end());
    }
    const bodyschema::ArrivalSnapshot snapshot = estimator.TakeSnapshot();
    if (snapshot.status == bodyschema::MappingStatus::kOk) CheckFinite(snapshot.positions);
    const int events = static_cast<int>(all.size() / n);
    bodyschema::Matrix matrix(n, events);
    for (int k = 0; k < events; ++k) {
      for (int s = 0; s < n; ++s) matrix(s, k) = all[static_cast<size_t>(k) * n + s];
    }
    bodyschema::FarFieldOptions options;
    options.dim = 2;
    const bodyschema::FarFieldResult fit = bodyschema::FitFarField(matrix, options);
    if (fit.status == bodyschema::MappingStatus::kOk) CheckFinite(fit.positions);
  } catch (const bodyschema::InputError&) {
  }
  return 0;
}
