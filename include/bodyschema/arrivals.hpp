// Arrival-time events: each event is the time at which each sensor
// saw one change (a touch, a sound, a shadow edge), not a sampled series. The
// per-event |t_j - t_i| of each pair take the place of the time-series
// path's TDOAs: a per-pair statistic turns them into a dissimilarity, and
// classical MDS maps it (docs/method.md, "Arrival-time events").
#ifndef BODYSCHEMA_ARRIVALS_HPP_
#define BODYSCHEMA_ARRIVALS_HPP_

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "bodyschema/enum_table.hpp"
#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

// One quantile of a stream in constant memory: the P-squared algorithm (Jain
// and Chlamtac, CACM 1985), five markers moved by piecewise-parabolic
// interpolation. Exact (linear interpolation between order statistics) while
// at most five values have been added; deterministic.
class StreamingQuantile {
 public:
  explicit StreamingQuantile(double probability = 0.5);  // in (0, 1)
  void Add(double value);
  int64_t count() const { return count_; }
  double Value() const;  // 0 when empty

 private:
  double probability_;
  int64_t count_ = 0;
  std::array<double, 5> heights_{};   // marker heights (the first values, sorted, until 5)
  std::array<double, 5> positions_{}; // marker positions, 1-based ranks
  std::array<double, 5> desired_{};   // desired positions
};

// How a pair's per-event |t_j - t_i| become one dissimilarity. Every
// statistic first drops the values above kArrivalFence x the pair's running
// median (wild arrival times: a missed onset, a reflection).
enum class ArrivalStatistic {
  kAuto,   // kMean or kUpper, whichever embeds with the lower stress
  kMean,   // the fenced mean: suits far-field (plane-wave) events
  kUpper,  // the fenced kArrivalUpperQuantile quantile: suits near-field events
};

// For touches spread over a patch, max/median of a pair's |t_j - t_i| stays
// below about 3 (and below 1.8 for plane waves): 4 leaves a margin.
inline constexpr double kArrivalFence = 4.0;
inline constexpr double kArrivalUpperQuantile = 0.99;

inline constexpr EnumName<ArrivalStatistic> kArrivalStatisticNames[] = {
    {ArrivalStatistic::kAuto, "auto"},
    {ArrivalStatistic::kMean, "mean"},
    {ArrivalStatistic::kUpper, "upper"}};
// Parses "auto", "mean" or "upper"; false for anything else.
bool ParseArrivalStatistic(const std::string& name, ArrivalStatistic* statistic);
std::string ArrivalStatisticName(ArrivalStatistic statistic);

// The state of an arrival-time estimate and what it maps to.
struct ArrivalSnapshot {
  int64_t events_seen = 0;     // events given to AddEvent
  int64_t events_skipped = 0;  // of which seen by fewer than two sensors
  ArrivalStatistic statistic = ArrivalStatistic::kMean;  // the one used (never kAuto)
  // Kruskal's stress-1 of each statistic's embedding; -1 where not computed
  double mean_stress = -1.0, upper_stress = -1.0;
  MappingStatus status = MappingStatus::kOk;
  std::string message;
  // n x dim, centred; in the arrival times' unit for kUpper (about distance /
  // wave speed), a fixed fraction of it for kMean
  Matrix positions;
  std::vector<int> unmeasured_sensors;  // never seen together with another sensor
  Dissimilarities dissimilarities;      // what was mapped
};

// Streams events into per-pair statistics: memory O(n^2), whatever the
// number of events.
class ArrivalEstimator {
 public:
  // num_sensors >= 2, dim in 1..3; std::invalid_argument otherwise.
  ArrivalEstimator(int num_sensors, int dim, ArrivalStatistic statistic);
  // About the bytes one of `num_sensors` sensors holds, with a snapshot's
  // n x n matrices: what a caller checks before making one.
  static double MemoryBytes(int num_sensors);

  // One event: a time per sensor (any unit), NaN where the sensor did not see
  // it. Returns false (and counts it as skipped) when fewer than two sensors
  // saw it. Non-NaN times must be finite (std::invalid_argument).
  bool AddEvent(std::span<const double> times);

  int num_sensors() const { return num_sensors_; }
  int64_t events_seen() const { return events_seen_; }
  int64_t events_skipped() const { return events_skipped_; }
  // Events in which sensor s was seen (its cell non-empty).
  int64_t sensor_events(int s) const { return sensor_events_[s]; }

  // The dissimilarities one statistic gives now (kMean or kUpper).
  Dissimilarities CurrentDissimilarities(ArrivalStatistic statistic) const;
  // Maps the current statistics (kAuto: both, keeps the lower stress).
  ArrivalSnapshot TakeSnapshot() const;

 private:
  struct PairStatistics {
    StreamingQuantile median{0.5};
    StreamingQuantile upper{kArrivalUpperQuantile};
    double fenced_sum = 0.0;
    int64_t fenced_count = 0;
    std::array<double, 5> first{};  // the first values, fenced once the median is known
  };
  void AddPairValue(PairStatistics& pair, double value);
  double PairValue(const PairStatistics& pair, ArrivalStatistic statistic) const;

  int num_sensors_, dim_;
  ArrivalStatistic statistic_;
  int64_t events_seen_ = 0, events_skipped_ = 0;
  std::vector<int64_t> sensor_events_;
  std::vector<PairStatistics> pairs_;  // i < j, row by row
};

}  // namespace bodyschema

#endif  // BODYSCHEMA_ARRIVALS_HPP_
