// The feed-and-evaluate loop.
#include "bodyschema/evaluation.hpp"

#include <algorithm>
#include <stdexcept>

namespace bodyschema {

EvaluationLoop::EvaluationLoop(TdoaEstimator* estimator, EvaluationSchedule schedule,
                               const Matrix* truth,
                               std::function<void(const Evaluation&)> on_evaluation)
    : estimator_(estimator),
      schedule_(std::move(schedule)),
      truth_(truth),
      on_evaluation_(std::move(on_evaluation)) {
  if (schedule_.every < 1) throw std::invalid_argument("EvaluationLoop: every must be >= 1");
  if (truth_ && (truth_->rows != estimator_->num_sensors() ||
                 truth_->cols != estimator_->options().dim)) {
    throw std::invalid_argument("EvaluationLoop: the truth must be num_sensors x dim");
  }
}

bool EvaluationLoop::Due(bool updated) const {
  if (schedule_.unit == EvaluationSchedule::Unit::kUpdates) {
    return updated && estimator_->updates() % schedule_.every == 0;
  }
  return estimator_->samples_seen() % schedule_.every == 0;
}

bool EvaluationLoop::IsExtra() const {
  const auto& extra = schedule_.extra_samples;
  return std::find(extra.begin(), extra.end(), estimator_->samples_seen()) != extra.end();
}

void EvaluationLoop::Evaluate(bool on_schedule, bool extra, bool at_end) {
  last_evaluated_ = estimator_->samples_seen();
  last_on_schedule_ = on_schedule;
  Evaluation evaluation;
  evaluation.on_schedule = on_schedule;
  evaluation.extra = extra;
  evaluation.at_end = at_end;
  evaluation.snapshot = estimator_->TakeSnapshot();
  if (truth_) {
    evaluation.errors = EvaluateSchema(*truth_, evaluation.snapshot.positions,
                                       evaluation.snapshot.unmeasured_sensors);
  }
  on_evaluation_(evaluation);
}

void EvaluationLoop::EvaluateIfAsked(bool updated) {
  const bool due = Due(updated), extra = IsExtra();
  if (due || extra) Evaluate(due, extra, false);
}

bool EvaluationLoop::AddSample(std::span<const double> values) { return Add(values, nullptr); }

bool EvaluationLoop::AddSampleWithTurn(std::span<const double> values, double turn) {
  return Add(values, &turn);
}

bool EvaluationLoop::Add(std::span<const double> values, const double* turn) {
  if (!started_) {
    started_ = true;
    EvaluateIfAsked(false);  // step 0: before the first sample
  }
  const bool updated =
      turn ? estimator_->AddSampleWithTurn(values, *turn) : estimator_->AddSample(values);
  EvaluateIfAsked(updated);
  return updated;
}

void EvaluationLoop::Finish() {
  if (!started_) {
    started_ = true;
    EvaluateIfAsked(false);
  }
  if (!schedule_.at_end) return;
  if (last_evaluated_ == estimator_->samples_seen() && last_on_schedule_) return;
  Evaluate(true, false, true);
}

}  // namespace bodyschema
