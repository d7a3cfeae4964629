// "Did you mean ...?": the valid name nearest to a misspelt one, for the
// messages of unknown commands, options, choices, scenario keys and
// behaviours.
#ifndef BODYSCHEMA_NEAREST_NAME_HPP_
#define BODYSCHEMA_NEAREST_NAME_HPP_

#include <optional>
#include <string>
#include <vector>

namespace bodyschema {

// The edit distance (Levenshtein: insertions, deletions, substitutions; a
// swap of two neighbours counts as one) between `a` and `b`, bytes compared
// case-insensitively.
int EditDistance(const std::string& a, const std::string& b);

// The name of `choices` nearest to `given`, when it is near enough to be a
// typo: at most a quarter of `given`'s length away (1 to 3 edits); the
// first in `choices` on a tie. nullopt when none is.
std::optional<std::string> NearestName(const std::string& given,
                                       const std::vector<std::string>& choices);

// " (did you mean 'X'?)" for NearestName's X, or "".
std::string DidYouMean(const std::string& given, const std::vector<std::string>& choices);

}  // namespace bodyschema

#endif  // BODYSCHEMA_NEAREST_NAME_HPP_
