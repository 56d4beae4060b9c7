#include "cellstress/mechanics/backbone.hpp"

#include <numeric>

namespace cellstress::mechanics {
namespace {

// Union-find with union by size and path halving.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n), size_(n, 1) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t find(std::size_t a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }
  std::size_t size_of(std::size_t a) { return size_[find(a)]; }

 private:
  std::vector<std::size_t> parent_, size_;
};

}  // namespace

Backbone find_backbone(std::size_t n_discs, const std::vector<DiscPair>& contacts, int min_contacts) {
  // Incident contacts of every disc, compressed (a self-contact appears twice).
  std::vector<std::size_t> start(n_discs + 1, 0);
  for (const DiscPair& c : contacts) {
    ++start[c.i + 1];
    ++start[c.j + 1];
  }
  for (std::size_t d = 1; d <= n_discs; ++d) start[d] += start[d - 1];
  std::vector<std::size_t> incident(start.back());
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < contacts.size(); ++k) {
      incident[fill[contacts[k].i]++] = k;
      incident[fill[contacts[k].j]++] = k;
    }
  }
  std::vector<int> degree(n_discs);
  for (std::size_t d = 0; d < n_discs; ++d) degree[d] = static_cast<int>(start[d + 1] - start[d]);

  // Repeated removal: a stack of discs below the threshold. A removed
  // disc's contacts go with it, lowering its neighbours' degrees.
  std::vector<char> removed(n_discs, 0), contact_removed(contacts.size(), 0);
  std::vector<std::size_t> stack;
  for (std::size_t d = 0; d < n_discs; ++d)
    if (degree[d] < min_contacts) {
      removed[d] = 1;
      stack.push_back(d);
    }
  while (!stack.empty()) {
    const std::size_t d = stack.back();
    stack.pop_back();
    for (std::size_t a = start[d]; a < start[d + 1]; ++a) {
      const std::size_t k = incident[a];
      if (contact_removed[k]) continue;
      contact_removed[k] = 1;
      const std::size_t other = contacts[k].i == d ? contacts[k].j : contacts[k].i;
      if (other == d) continue;
      if (--degree[other] < min_contacts && !removed[other]) {
        removed[other] = 1;
        stack.push_back(other);
      }
    }
  }

  // The largest component of what is left; scanning the discs in index
  // order, the first disc of a strictly larger component decides, so a tie
  // goes to the component with the lowest-index disc.
  DisjointSets sets(n_discs);
  for (std::size_t k = 0; k < contacts.size(); ++k)
    if (!contact_removed[k]) sets.unite(contacts[k].i, contacts[k].j);
  std::size_t best_size = 0, best_root = 0;
  for (std::size_t d = 0; d < n_discs; ++d) {
    if (removed[d]) continue;
    const std::size_t size = sets.size_of(d);
    if (size > best_size) {
      best_size = size;
      best_root = sets.find(d);
    }
  }

  Backbone result;
  result.member.assign(n_discs, 0);
  result.z.assign(n_discs, 0);
  if (best_size > 0) {
    for (std::size_t d = 0; d < n_discs; ++d)
      if (!removed[d] && sets.find(d) == best_root) {
        result.member[d] = 1;
        ++result.n_discs;
      }
    result.edges.reserve(contacts.size());
    for (std::size_t k = 0; k < contacts.size(); ++k)
      if (!contact_removed[k] && result.member[contacts[k].i]) {
        result.edges.push_back(k);
        ++result.z[contacts[k].i];
        ++result.z[contacts[k].j];
      }
  }
  for (std::size_t d = 0; d < n_discs; ++d)
    if (!result.member[d]) result.z[d] = static_cast<int>(start[d + 1] - start[d]);
  return result;
}

}  // namespace cellstress::mechanics
