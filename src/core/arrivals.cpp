// Arrival-time events: per-pair fenced statistics of |t_j - t_i|, then
// classical MDS (docs/method.md, "Arrival-time events").
#include "bodyschema/arrivals.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bodyschema/mds.hpp"

namespace bodyschema {

bool ParseArrivalStatistic(const std::string& name, ArrivalStatistic* statistic) {
  const auto parsed = ParseEnum(kArrivalStatisticNames, name);
  if (parsed) *statistic = *parsed;
  return parsed.has_value();
}

std::string ArrivalStatisticName(ArrivalStatistic statistic) {
  return EnumNameOf(kArrivalStatisticNames, statistic);
}

ArrivalEstimator::ArrivalEstimator(int num_sensors, int dim, ArrivalStatistic statistic)
    : num_sensors_(num_sensors), dim_(dim), statistic_(statistic) {
  if (num_sensors < 2) throw std::invalid_argument("arrival times need at least two sensors");
  if (dim < 1 || dim > 3) throw std::invalid_argument("dim must be 1, 2 or 3");
  sensor_events_.assign(num_sensors, 0);
  pairs_.resize(static_cast<size_t>(num_sensors) * (num_sensors - 1) / 2);
}

double ArrivalEstimator::MemoryBytes(int num_sensors) {
  const double n = num_sensors;
  return n * (n - 1) / 2 * static_cast<double>(sizeof(PairStatistics)) + 8.0 * 8.0 * n * n;
}

void ArrivalEstimator::AddPairValue(PairStatistics& pair, double value) {
  const int64_t before = pair.median.count();
  pair.median.Add(value);
  auto admit = [&pair](double v, double fence) {
    if (v <= fence) {
      pair.fenced_sum += v;
      ++pair.fenced_count;
      pair.upper.Add(v);
    }
  };
  if (before < 5) {
    pair.first[before] = value;  // fenced when the fifth arrives
    if (before == 4) {
      const double fence = kArrivalFence * pair.median.Value();
      for (double v : pair.first) admit(v, fence);
    }
  } else {
    admit(value, kArrivalFence * pair.median.Value());
  }
}

bool ArrivalEstimator::AddEvent(std::span<const double> times) {
  if (static_cast<int>(times.size()) != num_sensors_) {
    throw std::invalid_argument("AddEvent: one time per sensor expected");
  }
  int seen = 0;
  for (double t : times) {
    if (std::isnan(t)) continue;
    if (!std::isfinite(t)) throw std::invalid_argument("AddEvent: an infinite arrival time");
    ++seen;
  }
  ++events_seen_;
  if (seen < 2) {
    ++events_skipped_;
    return false;
  }
  size_t index = 0;
  for (int i = 0; i < num_sensors_; ++i) {
    if (std::isnan(times[i])) {
      index += num_sensors_ - 1 - i;
      continue;
    }
    ++sensor_events_[i];
    for (int j = i + 1; j < num_sensors_; ++j, ++index) {
      if (!std::isnan(times[j])) AddPairValue(pairs_[index], std::abs(times[j] - times[i]));
    }
  }
  return true;
}

double ArrivalEstimator::PairValue(const PairStatistics& pair, ArrivalStatistic statistic) const {
  const int64_t count = pair.median.count();
  if (count < 5) {
    // too few for the streaming estimators: the same statistics, exactly
    std::vector<double> values;
    const double fence = kArrivalFence * pair.median.Value();
    for (int64_t k = 0; k < count; ++k) {
      if (pair.first[k] <= fence) values.push_back(pair.first[k]);
    }
    std::sort(values.begin(), values.end());
    if (statistic == ArrivalStatistic::kMean) {
      double sum = 0.0;
      for (double v : values) sum += v;
      return sum / static_cast<double>(values.size());
    }
    StreamingQuantile upper(kArrivalUpperQuantile);
    for (double v : values) upper.Add(v);
    return upper.Value();
  }
  if (statistic == ArrivalStatistic::kMean) {
    return pair.fenced_sum / static_cast<double>(pair.fenced_count);
  }
  return pair.upper.Value();
}

Dissimilarities ArrivalEstimator::CurrentDissimilarities(ArrivalStatistic statistic) const {
  if (statistic == ArrivalStatistic::kAuto) {
    throw std::invalid_argument("CurrentDissimilarities: name kMean or kUpper");
  }
  const int n = num_sensors_;
  Dissimilarities d;
  d.num_sensors = n;
  d.values = Matrix(n, n);
  d.weights.assign(static_cast<size_t>(n) * n, 0.0);
  d.known.assign(static_cast<size_t>(n) * n, 0);
  size_t index = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j, ++index) {
      const PairStatistics& pair = pairs_[index];
      if (pair.median.count() == 0) continue;
      const double value = PairValue(pair, statistic);
      for (const auto& [a, b] : {std::pair{i, j}, std::pair{j, i}}) {
        const size_t k = static_cast<size_t>(a) * n + b;
        d.values.data[k] = value;
        d.weights[k] = static_cast<double>(pair.median.count());
        d.known[k] = 1;
      }
    }
  }
  return d;
}

namespace {

// A table whose differences are all 0 has no layout, and one too large to
// square gives NaN: each is a status with its reason, never positions at the
// origin with "stress 0" or a NaN in a result.
void RefuseDegenerate(const ArrivalSnapshot& snapshot, MappingResult* result) {
  if (result->status != MappingStatus::kOk) return;
  double largest = 0.0;
  bool finite = true;
  for (double v : snapshot.dissimilarities.values.data) {
    finite = finite && std::isfinite(v);
    largest = std::max(largest, v);
  }
  for (double v : result->positions.data) finite = finite && std::isfinite(v);
  const double stress = snapshot.statistic == ArrivalStatistic::kUpper ? snapshot.upper_stress
                                                                       : snapshot.mean_stress;
  if (!finite || !std::isfinite(stress)) {
    result->status = MappingStatus::kFailed;
    result->message =
        "a statistic of the arrival times is not finite (differences too large to compute "
        "with: give the times in a larger unit)";
  } else if (largest == 0.0) {
    result->status = MappingStatus::kNotEnoughData;
    result->message =
        "every pair's |t_j - t_i| is 0 (each event reached every sensor at once): there is no "
        "layout to find";
  } else {
    return;
  }
  result->positions = Matrix(result->positions.rows, result->positions.cols);
}

}  // namespace

ArrivalSnapshot ArrivalEstimator::TakeSnapshot() const {
  ArrivalSnapshot snapshot;
  snapshot.events_seen = events_seen_;
  snapshot.events_skipped = events_skipped_;
  auto map = [this](ArrivalStatistic statistic, double* stress, Dissimilarities* d) {
    *d = CurrentDissimilarities(statistic);
    MappingResult result = ClassicalMdsWithGaps(*d, dim_);
    *stress = result.status == MappingStatus::kOk ? MapStress(*d, result.positions) : -1.0;
    return result;
  };
  MappingResult result;
  if (statistic_ == ArrivalStatistic::kAuto) {
    Dissimilarities mean_d, upper_d;
    MappingResult mean = map(ArrivalStatistic::kMean, &snapshot.mean_stress, &mean_d);
    MappingResult upper = map(ArrivalStatistic::kUpper, &snapshot.upper_stress, &upper_d);
    // the statistic whose dissimilarities are the more nearly Euclidean in dim
    const bool pick_upper = upper.status == MappingStatus::kOk &&
                            (mean.status != MappingStatus::kOk ||
                             snapshot.upper_stress < snapshot.mean_stress);
    snapshot.statistic = pick_upper ? ArrivalStatistic::kUpper : ArrivalStatistic::kMean;
    result = pick_upper ? std::move(upper) : std::move(mean);
    snapshot.dissimilarities = pick_upper ? std::move(upper_d) : std::move(mean_d);
  } else {
    snapshot.statistic = statistic_;
    double* stress = statistic_ == ArrivalStatistic::kMean ? &snapshot.mean_stress
                                                           : &snapshot.upper_stress;
    result = map(statistic_, stress, &snapshot.dissimilarities);
  }
  RefuseDegenerate(snapshot, &result);
  snapshot.status = result.status;
  snapshot.message = result.message;
  snapshot.positions = std::move(result.positions);
  snapshot.unmeasured_sensors = std::move(result.unmeasured_sensors);
  return snapshot;
}

}  // namespace bodyschema
