// The options a user asks for and what the estimator makes of them: one
// resolution of preset + overrides + the method's defaults, and one name
// table per enum (names, parsing, the choices messages quote).
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "bodyschema/arrivals.hpp"
#include "bodyschema/estimator.hpp"
#include "bodyschema/positions_formats.hpp"

namespace bodyschema {
namespace {

// Every name parses to its value and back, no name or value twice, and the
// choices list every name once in the table's order.
template <typename Enum, size_t N>
void ExpectATable(const EnumName<Enum> (&table)[N], const std::string& choices) {
  std::set<std::string> names;
  std::set<int> values;
  for (const EnumName<Enum>& entry : table) {
    EXPECT_TRUE(names.insert(entry.name).second) << entry.name;
    EXPECT_TRUE(values.insert(static_cast<int>(entry.value)).second) << entry.name;
    EXPECT_EQ(ParseEnum(table, entry.name), entry.value) << entry.name;
    EXPECT_EQ(std::string(EnumNameOf(table, entry.value)), entry.name);
    EXPECT_FALSE(ParseEnum(table, std::string(entry.name) + " ").has_value());
  }
  EXPECT_FALSE(ParseEnum(table, "").has_value());
  EXPECT_EQ(EnumChoices(table), choices);
}

TEST(EnumTable, EveryEnumsNamesParseBackAndListAsChoices) {
  ExpectATable(kLagSearchBackendNames, "auto, direct, float32, fft or reference");
  ExpectATable(kMapperKindNames,
               "default, classical-mds, landmark-mds, weighted-smacof, sparse-smacof, isomap or nonmetric-smacof");
  ExpectATable(kEstimatorMethodNames, "paper, robust, similarity or fused");
  ExpectATable(kMappingStatusNames, "ok, not enough data or failed");
  ExpectATable(kEstimatorPresetNames, "khepera or quadruped");
  ExpectATable(kArrivalStatisticNames, "auto, mean or upper");
  ExpectATable(kPositionsFormatNames, "csv, json, yaml, urdf or odas");
  // the named functions agree with the tables
  LagSearchBackend backend{};
  EXPECT_TRUE(ParseLagSearchBackend("fft", &backend));
  EXPECT_EQ(backend, LagSearchBackend::kFft);
  EXPECT_FALSE(ParseLagSearchBackend("FFT", &backend));
  EXPECT_EQ(MapperKindName(MapperKind::kWeightedSmacof), "weighted-smacof");
}

TEST(EnumTable, ChoicesOfOneAndTwo) {
  enum class One { kA };
  enum class Two { kA, kB };
  static constexpr EnumName<One> one[] = {{One::kA, "a"}};
  static constexpr EnumName<Two> two[] = {{Two::kA, "a"}, {Two::kB, "b"}};
  EXPECT_EQ(EnumChoices(one), "a");
  EXPECT_EQ(EnumChoices(two), "a or b");
}

TEST(ResolveEstimatorOptions, ThePresetThenTheOverridesThenTheMethodsMapper) {
  const EstimatorOptions khepera = ResolveEstimatorOptions({});
  EXPECT_EQ(khepera.window, 60);
  EXPECT_EQ(khepera.max_lag, 90);
  EXPECT_EQ(khepera.dim, 2);
  // pairs auto: the mapper waits for the sensors (classical MDS below 2,048,
  // sparse SMACOF of the candidates from there)
  EXPECT_EQ(khepera.nearest_pairs, kAutoNearestPairs);
  EXPECT_EQ(khepera.mapper, MapperKind::kMethodDefault);
  EXPECT_EQ(TdoaEstimator(10, khepera).options().mapper, MapperKind::kClassicalMds);
  EstimatorOptions large = khepera;  // as an estimator of 2,048 sensors resolves it
  large.nearest_pairs = ResolvedNearestPairs(khepera, kNearestPairsFromSensors);
  EXPECT_EQ(large.nearest_pairs, kAutoNearestPartners);
  EXPECT_EQ(ResolvedMapper(large), MapperKind::kSparseSmacof);
  EstimatorChoices all_pairs;
  all_pairs.nearest_pairs = 0;
  EXPECT_EQ(ResolveEstimatorOptions(all_pairs).mapper, MapperKind::kClassicalMds);
  all_pairs.method = EstimatorMethod::kSimilarity;  // its own mapper never depends on them
  all_pairs.nearest_pairs = std::nullopt;
  EXPECT_EQ(ResolveEstimatorOptions(all_pairs).mapper, MapperKind::kIsomap);

  EstimatorChoices choices;
  choices.preset = EstimatorPreset::kQuadruped;
  choices.window = 50;
  choices.method = EstimatorMethod::kRobust;
  const EstimatorOptions robust = ResolveEstimatorOptions(choices);
  EXPECT_EQ(robust.window, 50);
  EXPECT_EQ(robust.max_lag, 200);  // the quadruped's
  EXPECT_EQ(robust.dim, 3);
  EXPECT_EQ(robust.method, EstimatorMethod::kRobust);
  EXPECT_EQ(robust.mapper, MapperKind::kMethodDefault);
  choices.nearest_pairs = 0;
  EXPECT_EQ(ResolveEstimatorOptions(choices).mapper, MapperKind::kWeightedSmacof);

  choices.mapper = MapperKind::kLandmarkMds;
  EXPECT_EQ(ResolveEstimatorOptions(choices).mapper, MapperKind::kLandmarkMds);
  choices.mapper = MapperKind::kMethodDefault;
  EXPECT_EQ(ResolveEstimatorOptions(choices).mapper, MapperKind::kWeightedSmacof);
  choices.follow_changes = false;
  EXPECT_FALSE(ResolveEstimatorOptions(choices).follow_changes);
}

TEST(ResolveEstimatorOptions, RefusesWhatTheOptionsRefuseNamingTheField) {
  EstimatorChoices choices;
  choices.window = 1;
  try {
    ResolveEstimatorOptions(choices);
    FAIL() << "window 1 was accepted";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "window");
    EXPECT_STREQ(e.what(), "window 1 must be >= 2");
  }
  EstimatorChoices paper_following;
  paper_following.follow_changes = true;
  try {
    ResolveEstimatorOptions(paper_following);
    FAIL() << "follow_changes was accepted with the paper's method";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "follow_changes");
  }
}

// A library user who sets the robust method and nothing else gets its mapper,
// not classical MDS.
TEST(EstimatorOptions, TheMethodsOwnMapperUnlessOneIsAskedFor) {
  EstimatorOptions options = EstimatorOptions::Khepera();
  EXPECT_EQ(options.mapper, MapperKind::kMethodDefault);
  options.method = EstimatorMethod::kRobust;
  EXPECT_EQ(TdoaEstimator(6, options).state().options.mapper, MapperKind::kWeightedSmacof);
  options.method = EstimatorMethod::kPaper;
  EXPECT_EQ(TdoaEstimator(6, options).state().options.mapper, MapperKind::kClassicalMds);
  options.mapper = MapperKind::kLandmarkMds;
  EXPECT_EQ(TdoaEstimator(6, options).state().options.mapper, MapperKind::kLandmarkMds);
  // "default" names no mapper of its own: resolved first, never created
  EXPECT_THROW(CreateMapper(MapperKind::kMethodDefault), std::invalid_argument);
  // and a state that says "default" resumes with the method's own too
  EstimatorState state = TdoaEstimator(6, EstimatorOptions::Khepera()).state();
  state.options.mapper = MapperKind::kMethodDefault;
  EXPECT_EQ(TdoaEstimator(state).state().options.mapper, MapperKind::kClassicalMds);
}

}  // namespace
}  // namespace bodyschema
