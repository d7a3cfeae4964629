// Event-like channels for the similarity cue (docs/method.md, "Event-like
// channels"): a taxel rests at one level, with noise, until it is touched.
// Pearson's r of such readings follows how a press shares its force between
// the taxels under it; r of their activity (beyond the noise, or not) follows
// whether they were touched together. Internal to the similarity and fused
// methods; the numbers live in EstimatorState's block and activity arrays.
#ifndef BODYSCHEMA_SRC_CORE_ACTIVATION_STATISTICS_HPP_
#define BODYSCHEMA_SRC_CORE_ACTIVATION_STATISTICS_HPP_

#include <span>
#include <vector>

#include "bodyschema/estimator_state.hpp"

namespace bodyschema::internal {

// A reading is active beyond this many noise sigmas from its rest level
// (the binary skin's own threshold: 10% of full scale over 2% noise).
inline constexpr double kActiveNoiseSigmas = 5.0;
// Gaussian noise of sigma has a median |step| between samples of
// 0.6745 sqrt(2) sigma.
inline constexpr double kNoiseSigmaPerMedianStep = 1.0 / (0.6744897501960817 * 1.4142135623730951);
// The blocks (buffer_length() samples each) whose medians give a sensor's
// rest level and step: the newest 64.
inline constexpr int kRestHistory = 64;
// A sensor is at rest when, over the blocks kept, at least kRestShare of
// its readings lie in the band and those vary (about their mean over all the
// blocks) no more than kRestVarianceRatio times its noise variance
// (measured: 0.9-1.3 for simulated taxels, 2-7 for the Khepera's light
// sensors and the quadruped's). Never active, it only ever read noise;
// else it is event-like if its active readings lie on average at least
// kActiveNoiseSigmasMean noise sigmas from rest (simulated taxels: 31-175),
// or with none in the blocks kept; else (a weak signal whose peaks pass the
// band by little, as light sensors' do: 5.7-7.8) it is continuous.
inline constexpr double kRestShare = 0.5;
inline constexpr double kRestVarianceRatio = 1.8;
inline constexpr double kActiveNoiseSigmasMean = 10.0;

enum class SensorActivity {
  kContinuous,  // its readings' r is the similarity cue
  kEventLike,   // its activity's r, with another event-like sensor
  kAtRest,      // never active, only noise about its rest level: unmeasured by the similarity
};

// Each sensor's rest level and median |step| (reading units): the medians of
// its kept blocks' (0 before the first block). Derived from the state, so
// not saved; the similarity stage keeps them between blocks.
struct RestLevels {
  std::vector<double> level, step;
};
RestLevels CurrentRestLevels(const EstimatorState& state);

// Samples whose products wait to be added to the upper triangle of a running
// sum of y y^T, as AddUpperProducts would add each: a batch goes in row by
// row, so the n x n sums (far larger than the caches at thousands of
// sensors) are read and written once per batch instead of once per sample.
// Each sum still adds its terms in the order of the samples, so it keeps its
// bits whatever the batch.
class PendingProducts {
 public:
  // the most samples that wait: their values stay within the caches
  static constexpr int kMostSamples = 32;
  // Copies y (n values) as the newest sample, and adds the batch to
  // `products` when it is full.
  void Add(std::span<const double> y, double* products);
  // Adds every waiting sample's products to `products`; then none wait.
  void AddTo(double* products);
  bool empty() const { return count_ == 0; }

 private:
  size_t n_ = 0;
  int count_ = 0;
  std::vector<double> samples_;  // count_ x n_
  std::vector<int> nonzero_;     // each sparse sample's nonzero columns, in turn
  std::vector<size_t> begin_;    // where a sample's columns start in nonzero_ (count_ + 1)
  std::vector<char> sparse_;     // a sample with nonzero values at under a quarter of n_
  std::vector<size_t> cursor_;   // AddTo's scratch
};

// A stage's space for the per-sample path, so that it allocates nothing,
// and the activity's products that wait (PendingProducts).
struct SampleScratch {
  std::vector<double> values;
  PendingProducts activity;
};

// After each sample is pushed and the similarity sums are added: measures a
// block when one ends (and updates `rest`), then adds the sample to the
// activity sums, its products to those that wait in scratch->activity.
// `rest` empty (a stage new to a resumed state) is derived first.
void AddActivationSample(EstimatorState* state, RestLevels* rest, SampleScratch* scratch);

// products[i * n + j] += y_i y_j for i <= j (the upper triangle of the
// running sum of y y^T, row-major). Only the nonzero y's pairs are visited
// when they are few (a skin's untouched taxels): a zero term adds +0 or -0,
// which leaves a sum started at +0 the same bits, so either path gives the
// same sums. `nonzero` is scratch.
void AddUpperProducts(std::span<const double> y, double* products, std::vector<int>* nonzero);

// One sample into running sums kept free of cancellation: y less the shift
// (y itself at the `first` sample), per sensor to `sum`. Leaves y shifted.
void ShiftSample(std::span<double> y, bool first, double* shift, double* sum);

// ShiftSample, then y's products per pair to `products` (AddUpperProducts;
// `nonzero` is scratch).
void AddShiftedSample(std::span<double> y, bool first, double* shift, double* sum, double* products,
                      std::vector<int>* nonzero);

// Pearson's r of every pair from running sums over `count` samples (sums
// per sensor, products i <= j row-major; the values' shift cancels), 1 on the
// diagonal; flat sensors (0 for a pair with one, 0 on their diagonal) marked
// in `flat`.
Matrix CorrelationsFromSums(int n, double count, const std::vector<double>& sum,
                            const std::vector<double>& products, std::vector<char>* flat);

// Per sensor, by the rules above (all kContinuous before the first block).
std::vector<SensorActivity> ClassifySensors(const EstimatorState& state);

// Throws (Inconsistent) unless the block and activity arrays are what the
// sums above can hold.
void CheckActivationStatistics(const EstimatorState& state);

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_ACTIVATION_STATISTICS_HPP_
