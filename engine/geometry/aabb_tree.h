#pragma once
// A static AABB tree over a caller's items, for exact nearest-shape searches
// (ClearanceMonitor, ProximityQuery): built once by median splits, searched
// branch-and-bound with a distance bound that the caller tightens as it goes.
//
// The items stay in the caller's vector (anything with an
// `Eigen::AlignedBox3d box` member, world frame [m]); building reorders them
// inside the range it covers, and a leaf names a range of that vector. One
// tree may hold several roots over disjoint ranges (a forest, one per obstacle).

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

namespace vsnet {

/// The squared gap [m^2] between boxes a and b, without a sqrt (the search
/// tests it for every node it reaches): -1 for overlapping boxes.
inline double box_gap2(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  double d2 = 0.0;
  bool apart = false;
  for (int i = 0; i < 3; ++i) {
    const double gap = std::max(a.min()[i] - b.max()[i], b.min()[i] - a.max()[i]);
    if (gap > 0.0) {
      d2 += gap * gap;
      apart = true;
    }
  }
  return apart ? d2 : -1.0;
}

/// Lower bound [m] of the distance between anything inside a and anything
/// inside b; overlapping boxes bound nothing (the shapes may penetrate
/// arbitrarily), so it is -infinity for them.
inline double box_lower_bound(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  const double d2 = box_gap2(a, b);
  return d2 >= 0.0 ? std::sqrt(d2) : -std::numeric_limits<double>::infinity();
}

/// box_lower_bound(a, b) >= bound from box_gap2(a, b) (up to the rounding of
/// bound^2, as far below the boxes' own as the sqrt's).
inline bool no_nearer(double gap2, double bound) {
  if (gap2 < 0.0) return bound == -std::numeric_limits<double>::infinity();
  return bound <= 0.0 || gap2 >= bound * bound;
}

class AabbTree {
 public:
  struct Node {
    Eigen::AlignedBox3d box;
    int left = -1, right = -1;  // children; -1 for a leaf
    int first = 0, count = 0;   // leaf: range in the items
  };
  static constexpr int kLeafSize = 4;  // items per leaf at most

  void reserve(std::size_t nodes) { nodes_.reserve(nodes); }
  bool empty() const { return nodes_.empty(); }
  const Node& node(int index) const { return nodes_[index]; }
  /// The box of everything under `index` (a root: of the whole range).
  const Eigen::AlignedBox3d& box(int index) const { return nodes_[index].box; }

  /// Builds a subtree over items[first, first + count) (count >= 1) and
  /// returns its root: a leaf of at most kLeafSize items, else a median split
  /// along the axis of the widest spread of box centres. Reorders the items
  /// inside that range.
  template <class Item>
  int build(std::vector<Item>& items, int first, int count) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    Eigen::AlignedBox3d box = items[first].box;
    Eigen::AlignedBox3d centres(items[first].box.center());
    for (int i = first; i < first + count; ++i) {
      box.extend(items[i].box);
      centres.extend(items[i].box.center());
    }
    nodes_[index].box = box;
    if (count <= kLeafSize) {
      nodes_[index].first = first;
      nodes_[index].count = count;
      return index;
    }
    int axis = 0;
    centres.sizes().maxCoeff(&axis);
    const int half = count / 2;
    std::nth_element(items.begin() + first, items.begin() + first + half,
                     items.begin() + first + count, [axis](const Item& a, const Item& b) {
                       return a.box.center()[axis] < b.box.center()[axis];
                     });
    const int left = build(items, first, half);
    const int right = build(items, first + half, count - half);
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
  }

  /// Recomputes the boxes of the subtree under `index` from its items' boxes
  /// (after they moved: same items, same tree, new bounds).
  template <class Item>
  const Eigen::AlignedBox3d& refit(int index, const std::vector<Item>& items) {
    Node& node = nodes_[index];
    if (node.left < 0) {
      node.box = items[node.first].box;
      for (int i = node.first; i < node.first + node.count; ++i) node.box.extend(items[i].box);
    } else {
      const int right = node.right;
      Eigen::AlignedBox3d box = refit(node.left, items);
      box.extend(refit(right, items));
      nodes_[index].box = box;  // the recursion may not reallocate, but reads stay simple
    }
    return nodes_[index].box;
  }

  /// Branch and bound under `root` for what is nearest to `query`: calls
  /// consider(i) for every item i (but `skip`, which the caller has already
  /// considered; -1 for none) whose box is nearer to `query` than `best` [m].
  /// consider lowers `best` (read again after every call) when item i is
  /// nearer; a subtree is pruned only when its box is no nearer than `best`,
  /// and the nearer child is visited first, as it tightens `best` for the other.
  template <class Item, class Consider>
  void search(int root, const std::vector<Item>& items, const Eigen::AlignedBox3d& query,
              const double& best, int skip, Consider&& consider) const {
    constexpr int kStack = 128;  // a median-split tree is never this deep
    int stack[kStack];
    int top = 0;
    stack[top++] = root;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (no_nearer(box_gap2(query, node.box), best)) continue;
      if (node.left < 0) {
        for (int i = node.first; i < node.first + node.count; ++i)
          if (i != skip && !no_nearer(box_gap2(query, items[i].box), best)) consider(i);
        continue;
      }
      const double dl = box_gap2(query, nodes_[node.left].box);
      const double dr = box_gap2(query, nodes_[node.right].box);
      if (top + 2 > kStack) throw std::logic_error("AabbTree: tree too deep");
      stack[top++] = dl <= dr ? node.right : node.left;
      stack[top++] = dl <= dr ? node.left : node.right;
    }
  }

 private:
  std::vector<Node> nodes_;
};

}  // namespace vsnet
