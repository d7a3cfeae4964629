// Labels renumbered in the order of their first member: body parts' clusters
// and cuts, and a truth's bodies. Internal.
#ifndef BODYSCHEMA_SRC_CORE_LABELS_HPP_
#define BODYSCHEMA_SRC_CORE_LABELS_HPP_

#include <map>
#include <vector>

namespace bodyschema::internal {

// 0.. in the order of the first member of each label.
template <typename Label>
std::vector<int> InOrderOfFirst(const std::vector<Label>& labels) {
  std::map<Label, int> renamed;
  std::vector<int> out(labels.size());
  for (size_t i = 0; i < labels.size(); ++i) {
    auto [it, added] = renamed.emplace(labels[i], static_cast<int>(renamed.size()));
    out[i] = it->second;
  }
  return out;
}

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_LABELS_HPP_
