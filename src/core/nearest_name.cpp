// The nearest valid name to a misspelt one (nearest_name.hpp).
#include "bodyschema/nearest_name.hpp"

#include <algorithm>
#include <cctype>

namespace bodyschema {

int EditDistance(const std::string& a, const std::string& b) {
  const size_t n = a.size(), m = b.size();
  auto same = [&](size_t i, size_t j) {
    return std::tolower(static_cast<unsigned char>(a[i])) ==
           std::tolower(static_cast<unsigned char>(b[j]));
  };
  // optimal string alignment: three rows of the dynamic programme
  std::vector<int> before(m + 1), previous(m + 1), current(m + 1);
  for (size_t j = 0; j <= m; ++j) previous[j] = static_cast<int>(j);
  for (size_t i = 1; i <= n; ++i) {
    current[0] = static_cast<int>(i);
    for (size_t j = 1; j <= m; ++j) {
      int d = std::min({previous[j] + 1, current[j - 1] + 1,
                        previous[j - 1] + (same(i - 1, j - 1) ? 0 : 1)});
      if (i > 1 && j > 1 && same(i - 1, j - 2) && same(i - 2, j - 1)) {
        d = std::min(d, before[j - 2] + 1);
      }
      current[j] = d;
    }
    before.swap(previous);
    previous.swap(current);
  }
  return previous[m];
}

std::optional<std::string> NearestName(const std::string& given,
                                       const std::vector<std::string>& choices) {
  // a quarter of the length, 1 to 3 edits: "khepera-dance" is not "khepera-random"
  const int allowed = std::clamp(static_cast<int>(given.size()) / 4, 1, 3);
  std::optional<std::string> best;
  int best_distance = allowed + 1;
  for (const std::string& choice : choices) {
    const int d = EditDistance(given, choice);
    if (d < best_distance) {
      best_distance = d;
      best = choice;
    }
  }
  return best;
}

std::string DidYouMean(const std::string& given, const std::vector<std::string>& choices) {
  const std::optional<std::string> nearest = NearestName(given, choices);
  return nearest ? " (did you mean '" + *nearest + "'?)" : "";
}

}  // namespace bodyschema
