#include "report/findings.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "report/document.hpp"

namespace bodyschema::report {
namespace {

using T = FindingThresholds;

FindingOutcome RotationSettlesFirst(const ExperimentSummary& s) {
  const auto settle = [&](const char* name) {
    return SettlingStep(s.curves.at(name), T::kSettleAbsolute, T::kSettleRelative);
  };
  const int64_t a = settle("rotate"), b = settle("random"), c = settle("avoid");
  FindingOutcome out;
  out.ours = "e_r settles (within " + Fixed(T::kSettleAbsolute, 2) + " + " +
             Fixed(100 * T::kSettleRelative, 0) + "% of its final value) at step " +
             std::to_string(a) + " for rotation, " + std::to_string(b) + " for random, " +
             std::to_string(c) + " for avoidance.";
  if (a < b && a < c) {
    out.verdict = Verdict::kAgrees;
    out.reason = "rotation repeats the same view every turn, so its TDOAs are consistent from "
                 "the first updates, as the paper explains.";
  } else {
    out.verdict = Verdict::kDisagrees;
    out.reason = "rotation does not settle first here.";
  }
  return out;
}

FindingOutcome RandomAndAvoidanceAlike(const ExperimentSummary& s) {
  const auto final_mean = [&](const char* name) { return s.curves.at(name).relative.back().mean; };
  const double fa = final_mean("rotate"), fb = final_mean("random"), fc = final_mean("avoid");
  const bool same = std::abs(fb - fc) <= T::kSameValueFraction * 0.5 * (fb + fc);
  const bool higher = fb > fa && fc > fa;
  FindingOutcome out;
  out.ours = "final e_r: rotation " + Fixed(fa) + ", random " + Fixed(fb) + ", avoidance " +
             Fixed(fc) + ".";
  out.verdict = same && higher ? Verdict::kAgrees
                : same || higher ? Verdict::kPartlyAgrees
                                 : Verdict::kDisagrees;
  if (out.verdict != Verdict::kAgrees) {
    out.reason = std::string(same ? "random and avoidance end close together"
                                  : "random and avoidance end apart") +
                 " (within " + Fixed(100 * T::kSameValueFraction, 0) + "% of their mean counts "
                 "as close), and " + (higher ? "both above rotation." : "not both above rotation.");
  }
  return out;
}

FindingOutcome QuadrupedConverges(const ExperimentSummary& s) {
  const Curve& q = s.curves.at("quadruped");
  const int k5 = q.IndexAt(5000), k10 = q.IndexAt(10000);
  FindingOutcome out;
  if (k5 < 0 || k10 < 0 || q.relative[k5].count == 0 || q.relative[k10].count == 0) {
    out.ours = "not measured: the runs are shorter than 10,000 steps.";
    return out;
  }
  const double e5 = q.relative[k5].mean, e10 = q.relative[k10].mean;
  const bool about = std::abs(e10 - T::kQuadrupedTarget) <= T::kQuadrupedTolerance;
  const bool high_first = e5 > T::kHighFirstRatio * e10;
  out.ours = "e_r " + Fixed(e5) + " at 5,000 steps, " + Fixed(e10) + " at 10,000, " +
             Fixed(q.relative.back().mean) + " at " + std::to_string(q.steps.back()) + ".";
  if (about && high_first) {
    out.verdict = Verdict::kAgrees;
  } else if (high_first) {
    out.verdict = Verdict::kPartlyAgrees;
    out.reason = std::string("the error is high early and falls after 5,000 steps, but at 10,000 "
                             "it is ") + (e10 > T::kQuadrupedTarget ? "above" : "below") +
                 " the paper's " + Fixed(T::kQuadrupedTarget, 1) +
                 " by more than " + Fixed(T::kQuadrupedTolerance, 1) +
                 ". The head scans in sweeps of one joint at a time; a sweep gives true delays "
                 "only to the sensors the light passes over, and the other pairs' lags in that "
                 "window are mostly noise, so the averaged TDOAs keep improving as sweeps add up.";
  } else {
    out.verdict = Verdict::kDisagrees;
    out.reason = "the error does not fall after 5,000 steps as the paper's does (see Fig. 7).";
  }
  return out;
}

// The chin sensor (light7): its distance from the centroid, estimated over
// true, and its average |TDOA| to the others against theirs among themselves.
FindingOutcome ChinTooFar(const ExperimentSummary& s) {
  std::vector<double> ratios, chin_lags, other_lags;
  for (const experiment::RunResult* r : RunsOf(s.results->runs, "quadruped", s.primary)) {
    const auto it = std::find(r->sensor_names.begin(), r->sensor_names.end(), "light7");
    if (it == r->sensor_names.end() || r->snapshots.empty()) continue;
    const int chin = static_cast<int>(it - r->sensor_names.begin());
    const Matrix& estimate = r->snapshots.back().aligned;
    const int n = r->truth.rows;
    std::vector<double> true_centroid(r->truth.cols, 0.0), estimated_centroid(r->truth.cols, 0.0);
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < r->truth.cols; ++c) {
        true_centroid[c] += r->truth(i, c) / n;
        estimated_centroid[c] += estimate(i, c) / n;
      }
    }
    double true_distance = 0.0, estimated_distance = 0.0;
    for (int c = 0; c < r->truth.cols; ++c) {
      true_distance += std::pow(r->truth(chin, c) - true_centroid[c], 2);
      estimated_distance += std::pow(estimate(chin, c) - estimated_centroid[c], 2);
    }
    if (true_distance > 0.0) ratios.push_back(std::sqrt(estimated_distance / true_distance));
    double chin_sum = 0.0, other_sum = 0.0;
    int other_count = 0;
    for (int i = 0; i < n; ++i) {
      if (i == chin) continue;
      chin_sum += r->final_dissimilarity(chin, i) / (n - 1);
      for (int j = i + 1; j < n; ++j) {
        if (j == chin) continue;
        other_sum += r->final_dissimilarity(i, j);
        ++other_count;
      }
    }
    chin_lags.push_back(chin_sum);
    if (other_count > 0) other_lags.push_back(other_sum / other_count);
  }
  FindingOutcome out;
  if (ratios.empty()) {
    out.ours = "not measured: no quadruped run has a sensor light7.";
    return out;
  }
  const MeanSd ratio = Summarise(ratios), chin_lag = Summarise(chin_lags),
               other_lag = Summarise(other_lags);
  out.ours = "at the end of the runs, the chin sensor (light7) is estimated " +
             Fixed(ratio.mean, 2) + " ± " + Fixed(ratio.sd, 2) +
             " times as far from the centroid as it truly is (aligned estimate). Its average "
             "|TDOA| to the other sensors is " + Fixed(chin_lag.mean, 0) +
             " samples; the other sensors' among themselves average " + Fixed(other_lag.mean, 0) +
             " (T = " + std::to_string(s.conditions.at("quadruped")->options.max_lag) + ").";
  if (ratio.mean > T::kTooFarRatio) {
    out.verdict = Verdict::kAgrees;
    out.reason = "it faces the ground and its readings hardly change; the lag that maximises a "
                 "correlation with noise is anywhere in [-T, T], so its average |TDOA| to every "
                 "other sensor is large and MDS pushes it out.";
  } else {
    out.verdict = Verdict::kDisagrees;
    out.reason = "here the head scan tilts the head far enough nose up (quadruped-walk's "
                 "neck_tilt_min and head_tilt_min) to bring the chin sensor into the light now "
                 "and then, so its readings change like the others' and its lags are about as "
                 "consistent (compare the two averages). The paper's Aibo, by its account, gave "
                 "that sensor little change.";
  }
  return out;
}

}  // namespace

const std::vector<Finding>& PaperFindings() {
  static const std::vector<Finding> findings = {
      {"Rotation converges first (Fig. 6).", {"rotate", "random", "avoid"}, RotationSettlesFirst},
      {"Random motion and obstacle avoidance converge to about the same value, higher than "
       "rotation's (Fig. 6).",
       {"rotate", "random", "avoid"},
       RandomAndAvoidanceAlike},
      {"The quadruped's e_r stays high until about 5,000 steps and reaches about 0.2 by 10,000 "
       "(Fig. 7).",
       {"quadruped"},
       QuadrupedConverges},
      {"The sensor under the chin is placed too far away (Fig. 8).", {"quadruped"}, ChinTooFar},
  };
  return findings;
}

std::string VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kAgrees: return "Agrees";
    case Verdict::kPartlyAgrees: return "Partly agrees";
    case Verdict::kDisagrees: return "Does not agree";
    case Verdict::kNotMeasured: return "-";
  }
  return "-";
}

std::string VerdictCell(const FindingOutcome& outcome) {
  if (outcome.verdict == Verdict::kNotMeasured) return "-";
  const std::string name = "**" + VerdictName(outcome.verdict) + "**";
  return outcome.reason.empty() ? name + "." : name + ": " + outcome.reason;
}

}  // namespace bodyschema::report
