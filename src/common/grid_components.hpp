#pragma once
// THE connected-component labelling of grid cells: the regions of cells that pass a test (unknown,
// traversable, frontier, free), 4- or 8-connected. One raster pass of union-find (path halving; a root
// is always its component's lowest index), then one pass that numbers the components.
#include <cstdint>
#include <vector>

#include "common/grid_geometry.hpp"

namespace botlab {

enum class Connectivity { kFour, kEight };

// Labels the cells of `geo` with member(x, y) true: (*label)[index] is its component's number, -1 for
// the other cells. Components are numbered 0, 1, ... in the row-major order of their first cell.
// When sizes is given it is filled with each component's cell count. `label` (and sizes) are resized,
// so a caller that keeps them between calls does not allocate. Returns the number of components.
template <class Member>
int label_components(const GridGeometry& geo, Connectivity connectivity, Member&& member, std::vector<int32_t>* label,
                     std::vector<int>* sizes = nullptr) {
  const int w = geo.width, h = geo.height;
  std::vector<int32_t>& root = *label;
  root.assign(geo.num_cells(), -1);
  auto find = [&root](int32_t i) {
    while (root[i] != i) {
      root[i] = root[root[i]];
      i = root[i];
    }
    return i;
  };
  auto unite = [&](int32_t a, int32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) root[a > b ? a : b] = a < b ? a : b;
  };
  const bool eight = connectivity == Connectivity::kEight;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!member(x, y)) continue;
      const int32_t i = y * w + x;
      root[i] = i;
      // The neighbours already visited: left, and the row below (its diagonals too when 8-connected).
      if (x > 0 && root[i - 1] >= 0) unite(i, i - 1);
      if (y > 0) {
        if (root[i - w] >= 0) unite(i, i - w);
        if (eight && x > 0 && root[i - w - 1] >= 0) unite(i, i - w - 1);
        if (eight && x + 1 < w && root[i - w + 1] >= 0) unite(i, i - w + 1);
      }
    }
  }
  // A parent has a lower index than its child, so in increasing order every parent already holds its
  // component's number when its children are reached.
  int count = 0;
  if (sizes) sizes->clear();
  for (int32_t i = 0; i < static_cast<int32_t>(root.size()); ++i) {
    if (root[i] < 0) continue;
    if (root[i] == i) {
      root[i] = count++;
      if (sizes) sizes->push_back(0);
    } else {
      root[i] = root[root[i]];
    }
    if (sizes) ++(*sizes)[root[i]];
  }
  return count;
}

}  // namespace botlab
