// Feeding an estimator while evaluating its schema on a schedule: the loop
// behind `estimate --history` (every N updates) and the experiment (every N
// samples, plus the steps of its figures), written once.
//
// Example (errors every 100 samples, and once more at the end):
//   bodyschema::EvaluationSchedule schedule;
//   schedule.unit = bodyschema::EvaluationSchedule::Unit::kSamples;
//   schedule.every = 100;
//   bodyschema::EvaluationLoop loop(&estimator, schedule, &truth,
//                                   [](const bodyschema::Evaluation& e) { use(e.errors); });
//   for (const auto& row : samples) loop.AddSample(row);
//   loop.Finish();
#ifndef BODYSCHEMA_EVALUATION_HPP_
#define BODYSCHEMA_EVALUATION_HPP_

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/estimator.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

// When to evaluate.
struct EvaluationSchedule {
  enum class Unit {
    kUpdates,  // when an update has just run and `updates` is a multiple of `every`
    kSamples,  // when `samples_seen` is a multiple of `every`, 0 included (before
               // the first sample)
  };
  Unit unit = Unit::kUpdates;
  int64_t every = 100;  // >= 1
  // also after the last sample (at Finish), unless that count was already
  // evaluated on the schedule
  bool at_end = false;
  // also when samples_seen reaches one of these (see Evaluation::extra), e.g.
  // the steps a figure shows
  std::vector<int64_t> extra_samples;
};

// One evaluation: the snapshot then, and the errors against the truth when
// the loop has one (errors.valid is false otherwise, or before any estimate).
//
// At most one evaluation per sample count, but for the end: when the last
// count was evaluated only as an extra, Finish evaluates it once more, on the
// schedule and at the end (and not extra), so that each flag is seen once.
struct Evaluation {
  bool on_schedule = true;  // the schedule (every, at_end) asked for it
  bool extra = false;       // samples_seen is one of extra_samples
  bool at_end = false;      // the evaluation after the last sample
  Snapshot snapshot;
  SchemaErrors errors;
};

class EvaluationLoop {
 public:
  // `estimator` and `truth` must outlive the loop; `truth` (optional) is in
  // the estimator's sensor order and dimension (see TruthForEstimate).
  // Throws std::invalid_argument if schedule.every < 1 or the truth's shape
  // does not match.
  EvaluationLoop(TdoaEstimator* estimator, EvaluationSchedule schedule, const Matrix* truth,
                 std::function<void(const Evaluation&)> on_evaluation);

  // Adds one sample to the estimator, evaluating where the schedule says
  // (for Unit::kSamples, step 0 is evaluated before the first sample).
  // Returns whether an update ran.
  bool AddSample(std::span<const double> values);
  // The same through TdoaEstimator::AddSampleWithTurn (options.ego_turn).
  bool AddSampleWithTurn(std::span<const double> values, double turn);
  // Evaluates at the end if the schedule asks for it (and step 0, if no
  // sample came at all).
  void Finish();

 private:
  bool Add(std::span<const double> values, const double* turn);
  bool Due(bool updated) const;
  bool IsExtra() const;
  void EvaluateIfAsked(bool updated);
  void Evaluate(bool on_schedule, bool extra, bool at_end);

  TdoaEstimator* estimator_;
  EvaluationSchedule schedule_;
  const Matrix* truth_;
  std::function<void(const Evaluation&)> on_evaluation_;
  bool started_ = false;
  int64_t last_evaluated_ = -1;  // samples_seen of the latest evaluation
  bool last_on_schedule_ = false;
};

}  // namespace bodyschema

#endif  // BODYSCHEMA_EVALUATION_HPP_
