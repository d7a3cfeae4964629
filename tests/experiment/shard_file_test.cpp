// A shard file reads back every field of every run bit for bit (NaN and
// infinities too), and a file that is not a shard's is refused naming it.
#include "experiment/shard_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "bodyschema/error.hpp"

namespace bodyschema::experiment {
namespace {

// Doubles that printing with too few digits would change: random mantissas
// over many exponents, the extremes, and the values JSON cannot spell.
double AwkwardDouble(std::mt19937_64& random) {
  const uint64_t bits = random();
  double value = 0.0;
  static_assert(sizeof(value) == sizeof(bits));
  std::memcpy(&value, &bits, sizeof(value));
  if (std::isnan(value)) return std::numeric_limits<double>::quiet_NaN();
  return value;  // any finite double, subnormals and infinities included
}

Matrix RandomMatrix(int rows, int cols, std::mt19937_64& random) {
  Matrix m(rows, cols);
  for (double& v : m.data) v = AwkwardDouble(random);
  return m;
}

RunResult RandomRun(std::mt19937_64& random, int run) {
  RunResult r;
  r.condition = "follow";
  r.method = EstimatorMethod::kFused;
  r.run = run;
  r.seed = random();
  r.steps = 10000;
  r.setting = {0.01, AwkwardDouble(random), {AwkwardDouble(random), -0.0, 1e-310}};
  r.sensor_names = {"s1", "s \"2\"", "\xc3\xa9"};
  r.truth = RandomMatrix(3, 2, random);
  for (int k = 0; k < 4; ++k) {
    SchemaErrors e;
    e.valid = k > 0;
    e.relative = AwkwardDouble(random);
    e.procrustes = AwkwardDouble(random);
    e.sensors_used = 3;
    e.frame_sensor = k % 3;
    e.frame_sensor_radius = AwkwardDouble(random);
    r.error_rows.push_back({100 * k, e});
  }
  r.snapshots = {{0, RandomMatrix(3, 2, random)}, {2000, RandomMatrix(3, 2, random)}};
  r.unmeasured_sensors = {2};
  r.final_dissimilarity = RandomMatrix(3, 3, random);
  r.final_dissimilarity.data[1] = std::numeric_limits<double>::quiet_NaN();
  r.final_dissimilarity.data[2] = -std::numeric_limits<double>::infinity();
  r.shadowed_fraction = AwkwardDouble(random);
  r.min_uprightness = AwkwardDouble(random);
  r.max_extent = std::numeric_limits<double>::infinity();
  r.bodies = {"base", "base", "turret"};
  r.positions_in_body = RandomMatrix(3, 3, random);
  r.parts = {1, 1, 2};
  return r;
}

// Equal bit for bit (NaN equal to NaN).
void ExpectSameBits(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(std::memcmp(&a[k], &b[k], sizeof(double)), 0) << k << ": " << a[k] << " " << b[k];
  }
}

std::vector<double> Numbers(const RunResult& r) {
  std::vector<double> v = {r.setting.step_seconds, r.setting.noise,    r.setting.light[0],
                           r.setting.light[1],     r.setting.light[2], r.shadowed_fraction,
                           r.min_uprightness,      r.max_extent};
  for (const Matrix* m : {&r.truth, &r.final_dissimilarity, &r.positions_in_body}) {
    v.insert(v.end(), m->data.begin(), m->data.end());
  }
  for (const PositionSnapshot& s : r.snapshots) {
    v.insert(v.end(), s.aligned.data.begin(), s.aligned.data.end());
  }
  for (const ErrorRow& row : r.error_rows) {
    v.insert(v.end(), {row.errors.relative, row.errors.procrustes, row.errors.frame_sensor_radius});
  }
  return v;
}

TEST(ShardFile, EveryRunReadsBackBitForBit) {
  std::mt19937_64 random(7);
  ShardFile shard;
  shard.version = "1.2.3";
  shard.plan = {{"robots", "khepera"}, {"runs", "2"}};
  shard.index = 3;
  shard.count = 4;
  shard.command = "bodyschema experiment --shard 3/4";
  shard.wall_seconds = 1.25;
  for (int run = 1; run <= 20; ++run) shard.runs.push_back(RandomRun(random, run));
  shard.parts_runs.push_back(RandomRun(random, 1));
  const ShardFile back = ParseShardFile(ShardFileText(shard), "shard.json");
  EXPECT_EQ(back.version, shard.version);
  EXPECT_EQ(back.plan, shard.plan);
  EXPECT_EQ(back.index, 3);
  EXPECT_EQ(back.count, 4);
  EXPECT_EQ(back.command, shard.command);
  ASSERT_EQ(back.runs.size(), shard.runs.size());
  ASSERT_EQ(back.parts_runs.size(), 1u);
  for (size_t k = 0; k < shard.runs.size(); ++k) {
    const RunResult &a = shard.runs[k], &b = back.runs[k];
    ExpectSameBits(Numbers(a), Numbers(b));
    EXPECT_EQ(a.condition, b.condition);
    EXPECT_EQ(a.method, b.method);
    EXPECT_EQ(a.run, b.run);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.sensor_names, b.sensor_names);
    EXPECT_EQ(a.unmeasured_sensors, b.unmeasured_sensors);
    EXPECT_EQ(a.bodies, b.bodies);
    EXPECT_EQ(a.parts, b.parts);
    ASSERT_EQ(a.error_rows.size(), b.error_rows.size());
    for (size_t e = 0; e < a.error_rows.size(); ++e) {
      EXPECT_EQ(a.error_rows[e].step, b.error_rows[e].step);
      EXPECT_EQ(a.error_rows[e].errors.valid, b.error_rows[e].errors.valid);
      EXPECT_EQ(a.error_rows[e].errors.frame_sensor, b.error_rows[e].errors.frame_sensor);
    }
  }
  // and writing what was read gives the same text
  EXPECT_EQ(ShardFileText(back), ShardFileText(shard));
}

std::string RefusalOf(const std::string& text) {
  try {
    ParseShardFile(text, "dir/shard.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ShardFile, WhatIsNotAShardFileIsRefusedNamingTheFile) {
  ShardFile shard;
  shard.version = "1";
  shard.runs.push_back(RunResult{});
  const std::string good = ShardFileText(shard);
  EXPECT_EQ(RefusalOf(good), "accepted");
  // truncated: the line and column of the end
  EXPECT_NE(RefusalOf(good.substr(0, 40)).find("dir/shard.json:"), std::string::npos);
  EXPECT_NE(RefusalOf(good.substr(0, 40)).find("invalid JSON"), std::string::npos);
  EXPECT_NE(RefusalOf("{\"scenario\": 1}").find("not a shard file"), std::string::npos);
  EXPECT_NE(RefusalOf("[1, 2]").find("not a shard file"), std::string::npos);
  std::string other_format = good;
  other_format.replace(other_format.find("\"format\": 1"), 11, "\"format\": 9");
  EXPECT_NE(RefusalOf(other_format).find("format 9"), std::string::npos);
  std::string bad_index = good;
  bad_index.replace(bad_index.find("\"shard\": 1"), 10, "\"shard\": 5");
  EXPECT_NE(RefusalOf(bad_index).find("shard 5 of 1"), std::string::npos);
  std::string bad_number = good;
  bad_number.replace(bad_number.find("\"max_extent\": 0.0"), 17, "\"max_extent\": \"x\"");
  EXPECT_NE(RefusalOf(bad_number).find("a number expected"), std::string::npos);
  std::string bad_method = good;
  bad_method.replace(bad_method.find("\"method\": \"paper\""), 17, "\"method\": \"magic\"");
  EXPECT_NE(RefusalOf(bad_method).find("unknown method 'magic'"), std::string::npos);
}

}  // namespace
}  // namespace bodyschema::experiment
