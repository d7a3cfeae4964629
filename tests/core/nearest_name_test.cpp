// "Did you mean": the edit distance against its recursive definition on
// random strings, and the suggestions a user's typos get.
#include "bodyschema/nearest_name.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <functional>
#include <map>
#include <random>

namespace bodyschema {
namespace {

// The optimal-string-alignment distance by its recursive definition.
int ReferenceDistance(const std::string& a, const std::string& b) {
  std::map<std::pair<size_t, size_t>, int> memo;
  std::function<int(size_t, size_t)> d = [&](size_t i, size_t j) -> int {
    if (i == 0) return static_cast<int>(j);
    if (j == 0) return static_cast<int>(i);
    const auto key = std::make_pair(i, j);
    if (auto it = memo.find(key); it != memo.end()) return it->second;
    auto eq = [&](size_t x, size_t y) { return std::tolower(a[x]) == std::tolower(b[y]); };
    int best = std::min({d(i - 1, j) + 1, d(i, j - 1) + 1, d(i - 1, j - 1) + (eq(i - 1, j - 1) ? 0 : 1)});
    if (i > 1 && j > 1 && eq(i - 1, j - 2) && eq(i - 2, j - 1)) best = std::min(best, d(i - 2, j - 2) + 1);
    return memo[key] = best;
  };
  return d(a.size(), b.size());
}

TEST(EditDistance, AgreesWithItsDefinitionOnRandomStrings) {
  std::mt19937 random(11);
  auto word = [&] {
    std::string w(random() % 8, 'a');
    for (char& c : w) c = "abcAB-"[random() % 6];
    return w;
  };
  for (int trial = 0; trial < 3000; ++trial) {
    const std::string a = word(), b = word();
    EXPECT_EQ(EditDistance(a, b), ReferenceDistance(a, b)) << a << " " << b;
  }
  EXPECT_EQ(EditDistance("window", "windw"), 1);
  EXPECT_EQ(EditDistance("robust", "rboust"), 1);  // a swap is one edit
  EXPECT_EQ(EditDistance("", "abc"), 3);
}

TEST(NearestName, SuggestsTheValidNameATypoMeant) {
  const std::vector<std::string> commands = {"estimate", "simulate", "experiment", "bench"};
  EXPECT_EQ(NearestName("estimat", commands), "estimate");
  EXPECT_EQ(NearestName("Simulate", commands), "simulate");
  EXPECT_EQ(NearestName("benhc", commands), "bench");
  EXPECT_EQ(NearestName("calibrate", commands), std::nullopt);  // nothing near
  // a shared prefix is no typo
  EXPECT_EQ(NearestName("khepera-dance", {"khepera-rotate", "khepera-random"}), std::nullopt);
  EXPECT_EQ(NearestName("khepera-rotat", {"khepera-rotate", "khepera-random"}), "khepera-rotate");
  EXPECT_EQ(DidYouMean("--windw", {"--window", "--max-lag"}), " (did you mean '--window'?)");
  EXPECT_EQ(DidYouMean("x", {"--window"}), "");
}

}  // namespace
}  // namespace bodyschema
