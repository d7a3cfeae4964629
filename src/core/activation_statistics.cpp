// Event-like channels: each sensor's rest level, noise and rest variance
// from its newest blocks, and running sums of its activity
// (activation_statistics.hpp).
#include "core/activation_statistics.hpp"

#include <algorithm>
#include <cmath>

#include "core/pair_statistics.hpp"
#include "core/product_kernels.hpp"

namespace bodyschema::internal {
namespace {

// The (m / 2 + 1)-th smallest of m values: exact, so a binary taxel at rest
// has a median |step| of exactly 0.
double UpperMedian(std::vector<double>* values) {
  auto middle = values->begin() + static_cast<ptrdiff_t>(values->size() / 2);
  std::nth_element(values->begin(), middle, values->end());
  return *middle;
}

double Band(const RestLevels& rest, int sensor) {
  return kActiveNoiseSigmas * kNoiseSigmaPerMedianStep * rest.step[sensor];
}

// Whether a reading of `sensor` is active: beyond its band about its rest level.
bool Active(const RestLevels& rest, int sensor, double reading) {
  return std::abs(reading - rest.level[sensor]) > Band(rest, sensor);
}

// Sensor c's rest level and step from its kept blocks.
void RestOf(const EstimatorState& state, int c, RestLevels* rest, std::vector<double>* scratch) {
  const size_t first = static_cast<size_t>(c) * kRestHistory;
  const size_t kept = static_cast<size_t>(std::min<int64_t>(state.rest_blocks, kRestHistory));
  std::vector<double>& values = *scratch;
  values.assign(state.block_level.begin() + first, state.block_level.begin() + first + kept);
  rest->level[c] = kept > 0 ? UpperMedian(&values) : 0.0;
  values.assign(state.block_step.begin() + first, state.block_step.begin() + first + kept);
  rest->step[c] = kept > 0 ? UpperMedian(&values) : 0.0;
}

// The ring, oldest sample first, is one block (activation_statistics.hpp).
void MeasureBlock(EstimatorState* state, RestLevels* rest, std::vector<double>* scratch) {
  const int n = state->num_sensors, L = state->options.buffer_length();
  const size_t slot = static_cast<size_t>(state->rest_blocks % kRestHistory);
  ++state->rest_blocks;  // the block below is kept from here on
  std::vector<double>& values = *scratch;
  std::vector<double> block(static_cast<size_t>(L)), steps(static_cast<size_t>(L - 1));
  for (int c = 0; c < n; ++c) {
    for (int k = 0; k < L; ++k) {
      block[k] = state->ring[static_cast<size_t>((state->ring_head + k) % L) * n + c];
    }
    for (int k = 1; k < L; ++k) steps[k - 1] = std::abs(block[k] - block[k - 1]);
    const size_t first = static_cast<size_t>(c) * kRestHistory;
    values = block;
    state->block_level[first + slot] = UpperMedian(&values);
    state->block_step[first + slot] = UpperMedian(&steps);
    RestOf(*state, c, rest, scratch);
    // the readings at rest, as offsets from the similarity's shift (fixed
    // per sensor, so blocks of other rest levels pool)
    const double level = rest->level[c], shift = state->similarity_shift[c];
    int64_t at_rest = 0;
    double sum = 0.0, square = 0.0, beyond = 0.0;
    for (double v : block) {
      if (Active(*rest, c, v)) {
        beyond += std::abs(v - level);
        continue;
      }
      ++at_rest, sum += v - shift, square += (v - shift) * (v - shift);
    }
    state->block_rest_count[first + slot] = at_rest;
    state->block_rest_sum[first + slot] = sum;
    state->block_rest_square[first + slot] = square;
    state->block_active_deviation[first + slot] = beyond;
  }
}

// Adds the activity of the sample `back` samples before the newest (0: the
// newest) to the sums: the share of the `activity_window` samples ending
// there beyond the band.
void AddActivity(EstimatorState* state, const RestLevels& rest, int back, SampleScratch* scratch) {
  const int n = state->num_sensors, L = state->options.buffer_length();
  const int window = state->options.activity_window;
  std::vector<double>& activity = scratch->values;
  activity.assign(static_cast<size_t>(n), 0.0);
  // the newest sample sits in the slot before ring_head
  for (int k = back + 1; k <= back + window; ++k) {
    const double* row =
        state->ring.data() + static_cast<size_t>((state->ring_head - k + L) % L) * n;
    for (int c = 0; c < n; ++c) {
      activity[c] += Active(rest, c, row[c]) ? 1.0 : 0.0;
    }
  }
  for (int c = 0; c < n; ++c) {
    activity[c] /= window;
    state->activity_sum[c] += activity[c];
  }
  scratch->activity.Add(activity, state->activity_products.data());
  ++state->activity_count;
}

// The activity's window from the first block (the ring, oldest first, with
// its band): the median length of the runs of active readings of the sensors
// at rest at least kRestShare of it (taxels; a light sensor's readings leave
// its noise band most of the time), at least kDefaultActivityWindow. A
// contact's length follows the skin's sample rate: 6 samples at 30 a second
// on the touch generator, 16-21 at 100 (docs/results.md, "Smoothing").
int ChooseActivityWindow(const EstimatorState& state, const RestLevels& rest) {
  const int n = state.num_sensors, L = state.options.buffer_length();
  std::vector<double> runs;
  for (int c = 0; c < n; ++c) {
    int at_rest = 0, run = 0;
    std::vector<double> own;
    for (int k = 0; k < L; ++k) {
      const double v = state.ring[static_cast<size_t>((state.ring_head + k) % L) * n + c];
      if (Active(rest, c, v)) {
        ++run;
        continue;
      }
      ++at_rest;
      if (run > 0) own.push_back(run);
      run = 0;
    }
    if (run > 0) own.push_back(run);
    if (at_rest >= kRestShare * L) runs.insert(runs.end(), own.begin(), own.end());
  }
  const int least = std::min(kDefaultActivityWindow, L), most = std::max(least, L / 4);
  if (runs.empty()) return least;
  return std::clamp(static_cast<int>(UpperMedian(&runs)), least, most);
}

// Past a quarter of the sensors nonzero, the contiguous rows are the faster
// path for a sample's products; below, its nonzero pairs only.
bool FewNonzero(size_t nonzero, size_t n) { return 4 * nonzero < n; }

// products[i * n + j] += y_i y_j for the pairs i <= j of the sorted `columns`.
void AddPairProducts(const double* y, std::span<const int> columns, size_t n, double* products) {
  for (size_t a = 0; a < columns.size(); ++a) {
    const size_t i = static_cast<size_t>(columns[a]);
    double* row = products + i * n;
    for (size_t b = a; b < columns.size(); ++b) row[columns[b]] += y[i] * y[columns[b]];
  }
}

}  // namespace

void AddUpperProducts(std::span<const double> y, double* products, std::vector<int>* nonzero) {
  const size_t n = y.size();
  nonzero->clear();
  for (size_t c = 0; c < n; ++c) {
    if (y[c] != 0.0) nonzero->push_back(static_cast<int>(c));
  }
  if (FewNonzero(nonzero->size(), n)) {
    AddPairProducts(y.data(), *nonzero, n, products);
    return;
  }
  for (const int i : *nonzero) {
    double* row = products + static_cast<size_t>(i) * n;
    for (size_t j = i; j < n; ++j) row[j] += y[i] * y[j];
  }
}

void PendingProducts::Add(std::span<const double> y, double* products) {
  if (count_ == 0) {
    n_ = y.size();
    samples_.resize(n_ * kMostSamples);
    begin_.assign(1, 0);
    nonzero_.clear();
    sparse_.clear();
  }
  std::copy(y.begin(), y.end(), samples_.begin() + static_cast<std::ptrdiff_t>(count_ * n_));
  const size_t first = nonzero_.size();
  for (size_t c = 0; c < n_; ++c) {
    if (y[c] != 0.0) nonzero_.push_back(static_cast<int>(c));
  }
  const bool sparse = FewNonzero(nonzero_.size() - first, n_);  // as AddUpperProducts
  if (!sparse) nonzero_.resize(first);
  sparse_.push_back(sparse);
  begin_.push_back(nonzero_.size());
  if (++count_ == kMostSamples) AddTo(products);
}

void PendingProducts::AddTo(double* products) {
  if (count_ == 0) return;
  // sparse samples only (a skin touched in a few places): each one's pairs in
  // turn, as AddUpperProducts, touch little of the sums
  if (std::all_of(sparse_.begin(), sparse_.end(), [](char sparse) { return sparse != 0; })) {
    for (int s = 0; s < count_; ++s) {
      AddPairProducts(samples_.data() + static_cast<size_t>(s) * n_,
                      std::span<const int>(nonzero_).subspan(begin_[s], begin_[s + 1] - begin_[s]),
                      n_, products);
    }
    count_ = 0;
    return;
  }
  cursor_.assign(begin_.begin(), begin_.end() - 1);
  const double* dense[kMostSamples];
  double scale[kMostSamples];
  for (size_t i = 0; i < n_; ++i) {
    double* row = products + i * n_;
    // row i of each sample in turn, so that each sum adds them in order:
    // a run of dense samples in one pass over the row
    int run = 0;
    for (int s = 0; s < count_; ++s) {
      const double* y = samples_.data() + static_cast<size_t>(s) * n_;
      if (y[i] == 0.0) continue;  // a zero row adds +0 or -0 only
      if (!sparse_[s]) {
        dense[run] = y + i;
        scale[run++] = y[i];
        continue;
      }
      AddScaledRows(row + i, dense, scale, run, n_ - i);
      run = 0;
      size_t& b = cursor_[s];
      while (nonzero_[b] < static_cast<int>(i)) ++b;  // y[i] != 0: i is among them
      for (size_t k = b; k < begin_[s + 1]; ++k) row[nonzero_[k]] += y[i] * y[nonzero_[k]];
    }
    AddScaledRows(row + i, dense, scale, run, n_ - i);
  }
  count_ = 0;
}

void ShiftSample(std::span<double> y, bool first, double* shift, double* sum) {
  for (size_t c = 0; c < y.size(); ++c) {
    if (first) shift[c] = y[c];
    y[c] -= shift[c];
    sum[c] += y[c];
  }
}

void AddShiftedSample(std::span<double> y, bool first, double* shift, double* sum, double* products,
                      std::vector<int>* nonzero) {
  ShiftSample(y, first, shift, sum);
  AddUpperProducts(y, products, nonzero);
}

RestLevels CurrentRestLevels(const EstimatorState& state) {
  RestLevels rest;
  rest.level.assign(static_cast<size_t>(state.num_sensors), 0.0);
  rest.step.assign(static_cast<size_t>(state.num_sensors), 0.0);
  std::vector<double> scratch;
  for (int c = 0; c < state.num_sensors; ++c) RestOf(state, c, &rest, &scratch);
  return rest;
}

void AddActivationSample(EstimatorState* state, RestLevels* rest, SampleScratch* scratch) {
  const int L = state->options.buffer_length();
  if (rest->level.size() != static_cast<size_t>(state->num_sensors)) {
    *rest = CurrentRestLevels(*state);
  }
  if (state->samples_seen >= L && state->samples_seen % L == 0) {
    const bool first = state->rest_blocks == 0;
    MeasureBlock(state, rest, &scratch->values);
    // the ring's earlier samples, oldest first, with the first block's band:
    // so the activity sums hold every sample from the window-th on
    if (first) {
      int& window = state->options.activity_window;
      if (window == 0) window = ChooseActivityWindow(*state, *rest);
      for (int back = L - window; back >= 1; --back) AddActivity(state, *rest, back, scratch);
    }
  }
  if (state->rest_blocks > 0) AddActivity(state, *rest, 0, scratch);
}

std::vector<SensorActivity> ClassifySensors(const EstimatorState& state) {
  const int n = state.num_sensors;
  std::vector<SensorActivity> kinds(static_cast<size_t>(n), SensorActivity::kContinuous);
  if (state.activity_count == 0) return kinds;
  const size_t kept = static_cast<size_t>(std::min<int64_t>(state.rest_blocks, kRestHistory));
  const double readings = static_cast<double>(kept) * state.options.buffer_length();
  const RestLevels rest = CurrentRestLevels(state);
  for (int c = 0; c < n; ++c) {
    const size_t first = static_cast<size_t>(c) * kRestHistory;
    double at_rest = 0.0, sum = 0.0, square = 0.0, beyond = 0.0;
    for (size_t k = first; k < first + kept; ++k) {
      at_rest += static_cast<double>(state.block_rest_count[k]);
      sum += state.block_rest_sum[k];
      square += state.block_rest_square[k];
      beyond += state.block_active_deviation[k];
    }
    if (at_rest < kRestShare * readings) continue;
    // the variance at rest over the blocks kept; a binary taxel's is 0, or rounding
    const double noise = kNoiseSigmaPerMedianStep * rest.step[c];
    const double mean = sum / at_rest, mean_square = square / at_rest;
    if (mean_square - mean * mean > kRestVarianceRatio * noise * noise + 1e-12 * mean_square) {
      continue;
    }
    if (state.activity_sum[c] == 0.0) {
      kinds[c] = SensorActivity::kAtRest;
      continue;
    }
    // noise's own tails pass the band by little, a touch by far; a sensor
    // quiet in the blocks kept but active before keeps its activity
    const double active_readings = readings - at_rest;
    const bool clear =
        active_readings == 0.0 || beyond >= kActiveNoiseSigmasMean * noise * active_readings;
    if (clear) kinds[c] = SensorActivity::kEventLike;
  }
  return kinds;
}

void CheckActivationStatistics(const EstimatorState& s) {
  const size_t n = s.num_sensors;
  const int64_t L = s.options.buffer_length();
  // a state resumed from a version-5 file starts these at its next block
  // (then the activity sums hold fewer samples than the similarity's)
  const bool fresh = s.rest_blocks > 0 && s.rest_blocks == s.samples_seen / L;
  const int64_t all = std::max<int64_t>(0, s.samples_seen - s.options.activity_window + 1);
  // the window is chosen at the first block, if not given
  if (s.rest_blocks > 0 && s.options.activity_window < 1) {
    Inconsistent("the activity window is unset after the first block");
  }
  if (s.rest_blocks < 0 || s.rest_blocks > s.samples_seen / L || s.activity_count < 0 ||
      s.activity_count > all || (fresh && s.activity_count != all) ||
      (s.rest_blocks == 0) != (s.activity_count == 0)) {
    Inconsistent("rest_blocks or activity_count disagrees with samples_seen");
  }
  const size_t kept = static_cast<size_t>(std::min<int64_t>(s.rest_blocks, kRestHistory));
  for (size_t i = 0; i < n; ++i) {
    const size_t first = i * kRestHistory;
    for (size_t k = first; k < first + kRestHistory; ++k) {
      const bool used = k < first + kept;
      if (!std::isfinite(s.block_level[k]) || !(s.block_step[k] >= 0.0) ||
          !std::isfinite(s.block_step[k]) || s.block_rest_count[k] < 0 ||
          s.block_rest_count[k] > L || !std::isfinite(s.block_rest_sum[k]) ||
          !(s.block_active_deviation[k] >= 0.0) || !std::isfinite(s.block_active_deviation[k]) ||
          (s.block_rest_count[k] == L && s.block_active_deviation[k] != 0.0) ||
          !(s.block_rest_square[k] >= 0.0) || !std::isfinite(s.block_rest_square[k]) ||
          (!used && (s.block_level[k] != 0.0 || s.block_step[k] != 0.0 ||
                     s.block_rest_count[k] != 0 || s.block_rest_sum[k] != 0.0 ||
                     s.block_active_deviation[k] != 0.0 || s.block_rest_square[k] != 0.0))) {
        Inconsistent("block statistics out of range");
      }
    }
    if (!(s.activity_sum[i] >= 0.0 && s.activity_sum[i] <= s.activity_count * (1.0 + 1e-12))) {
      Inconsistent("activity_sum out of range");
    }
    for (size_t j = 0; j < n; ++j) {
      const double p = s.activity_products[i * n + j];
      // activities lie in [0, 1]: a product sum is at most either sensor's sum
      const double bound = std::min(s.activity_sum[i], s.activity_sum[j]) * (1.0 + 1e-9);
      if ((j < i && p != 0.0) || (j >= i && !(p >= 0.0 && p <= bound + 1e-300))) {
        Inconsistent("activity_products out of range");
      }
    }
  }
}

}  // namespace bodyschema::internal
