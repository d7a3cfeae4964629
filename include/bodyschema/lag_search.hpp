// Similarity Extraction Module: all-pairs windowed normalised cross-correlation
// with lag search (paper eqs. 1-6).
#ifndef BODYSCHEMA_LAG_SEARCH_HPP_
#define BODYSCHEMA_LAG_SEARCH_HPP_

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "bodyschema/enum_table.hpp"

namespace bodyschema {

// The samples one SEM update looks at: for each of `num_sensors` channels the
// newest L = window + 2 * max_lag samples, oldest first.
//
// Layout: samples[sensor * length() + k], k = 0 (oldest) .. L - 1 (newest).
//
// Window placement (docs/method.md): sensor i's window is samples k = T .. T + w - 1
// (the middle of the buffer); for lag dt in [-T, T] sensor j's window is
// k = T - dt .. T - dt + w - 1, i.e. X_j(k - dt).
struct SensorWindows {
  int num_sensors = 0;
  int window = 0;   // w, samples
  int max_lag = 0;  // T, samples
  std::vector<double> samples;

  int length() const { return window + 2 * max_lag; }
  const double* channel(int sensor) const {
    return samples.data() + static_cast<size_t>(sensor) * length();
  }
};

// The result of one SEM update, n x n row-major (entry i * n + j).
//
// Sign convention (eq. 3): tdoa[i][j] = argmax_dt R_ij(dt). A positive value
// means sensor j sees a change tdoa[i][j] samples BEFORE sensor i; if channel
// j is channel i delayed by k samples, tdoa[i][j] = -k and tdoa[j][i] = +k.
// Ties go to the largest dt (the first maximum scanning dt from +T to -T).
//
// valid[i][j] is 0 when the pair has no measurement in this update: sensor
// i's window, or every lagged window of sensor j, has (near) zero variance, so
// the correlation is undefined. Then tdoa and peak hold 0 and must be ignored.
// Lags whose lagged window of j is flat are skipped in the argmax.
struct LagSearchResult {
  int num_sensors = 0;
  std::vector<int> tdoa;                // dT_ij, samples (eqs. 3, 4, 6)
  std::vector<double> peak_correlation;  // R_ij(dT_ij), in [-1, 1] (eq. 5)
  std::vector<uint8_t> valid;           // 1 = measured in this update

  void Resize(int n);
};

// An ordered pair whose lag a search measures (LagSearch::SearchPairs): the
// candidate pairs of a large array, so that work and memory go with the pairs
// kept instead of n^2. (i, j) is LagSearchResult's entry i * n + j.
struct SensorPair {
  int i = 0;
  int j = 0;
  bool operator==(const SensorPair&) const = default;
};

// One SEM update over a list of pairs: entry k is what LagSearchResult holds
// at (pairs[k].i, pairs[k].j), with its sign convention and validity.
struct PairLagResult {
  std::vector<int> tdoa;
  std::vector<double> peak_correlation;
  std::vector<uint8_t> valid;

  void Resize(size_t num_pairs);
};

// A window counts as flat (zero variance, no defined correlation) when its
// variance is at most 1e-12 of its channel's variance over the whole buffer,
// plus 1e-20 of the channel's mean square there (to absorb the rounding of a
// constant's two-pass variance): so a dead channel, or one constant for a
// whole window, gives no measurement. docs/method.md, "Flat windows".

// The lag-search backends. All compute the same quantity; they differ in speed.
enum class LagSearchBackend {
  kReference,  // direct from the definition: a Pearson correlation per lag
  kDirect,     // normalised operands + vectorised sliding dot products
  // the sliding dot products in float32, register-blocked (AVX-512, AVX2 or
  // portable, chosen at run time; the same bits on each); the peak at the
  // chosen lag recomputed in float64. It may pick another lag than float64
  // only at a near-tie, within a bound docs/method.md ("float32") derives.
  kFloat32,
  // each template's correlations with a channel from an inverse FFT of length
  // N (the smallest power of two >= w + 2T) of the product of their spectra,
  // in float32, two templates per transform; the peak at the chosen lag
  // recomputed in float64. Faster from large windows and lag ranges on
  // (docs/results.md). It may pick another lag than float64 only at a
  // near-tie, within a bound docs/method.md ("fft") derives.
  kFft,
  // the default: by the number of sensors (ChooseLagSearchBackend), from a
  // table measured on every backend (docs/results.md). LagSearch::backend()
  // names the choice.
  kAuto,
};

// The backends' names, in the order messages list them (enum_table.hpp).
inline constexpr EnumName<LagSearchBackend> kLagSearchBackendNames[] = {
    {LagSearchBackend::kAuto, "auto"},     {LagSearchBackend::kDirect, "direct"},
    {LagSearchBackend::kFloat32, "float32"}, {LagSearchBackend::kFft, "fft"},
    {LagSearchBackend::kReference, "reference"}};
// Parses a name of the table; false for anything else.
bool ParseLagSearchBackend(const std::string& name, LagSearchBackend* backend);
std::string LagSearchBackendName(LagSearchBackend backend);

// One SEM update over a SensorWindows. Implementations may keep scratch memory
// between calls, so one object must not be used from two threads at once.
class LagSearch {
 public:
  virtual ~LagSearch() = default;
  virtual LagSearchBackend backend() const = 0;
  // Fills `result` (resized to windows.num_sensors).
  virtual void Search(const SensorWindows& windows, LagSearchResult* result) = 0;
  // Fills `result` (resized to pairs.size()) with each listed pair's lag, peak
  // and validity: Search's at that entry, bit for bit, for any list order and
  // thread count. O(pairs (2T + 1) w) work and O(n L + pairs) memory. Throws
  // std::invalid_argument for a sensor out of range. The fast backends take
  // each lagged channel's pairs together, their templates gathered into the
  // blocks their kernels run (a template's lane never changes its bits).
  virtual void SearchPairs(const SensorWindows& windows, std::span<const SensorPair> pairs,
                           PairLagResult* result) = 0;
};

// The backend that `backend` means for `num_sensors` sensors: itself, unless
// it is kAuto. kAuto is fft from kFftFromSensors sensors on, below that
// float32 where the CPU runs its vector kernels (AVX-512, or AVX2 with FMA),
// else direct: the fastest measured at each size, for windows of 20 to 400
// samples and T of 30 to 1000 (docs/results.md).
inline constexpr int kFftFromSensors = 32;
LagSearchBackend ChooseLagSearchBackend(LagSearchBackend backend, int num_sensors);

// `threads`: how many threads one Search may use (direct, float32 and fft:
// over the lagged channels, for searches large enough to gain; reference:
// always one). The result is the same bits for any thread count.
// `num_sensors`: what kAuto chooses for (ChooseLagSearchBackend).
std::unique_ptr<LagSearch> CreateLagSearch(LagSearchBackend backend, int threads = 1,
                                           int num_sensors = 0);

}  // namespace bodyschema

#endif  // BODYSCHEMA_LAG_SEARCH_HPP_
