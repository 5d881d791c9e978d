#include "nav/perception/obstacle_memory_tree.h"

namespace autochair::nav::perception::internal {

std::size_t MemoryTree::KeepOnlyXY(unsigned lo_x, unsigned hi_x, unsigned lo_y, unsigned hi_y) {
  if (root == nullptr) return 0;
  lo_x_ = lo_x;
  hi_x_ = hi_x;
  lo_y_ = lo_y;
  hi_y_ = hi_y;
  const std::size_t before = tree_size;
  if (!nodeHasChildren(root)) {
    // A root without children is the whole key space as one leaf; it cannot lie in a window.
    clear();
    return before;
  }
  KeepRecurs(root, 0, 0, 0);
  if (!nodeHasChildren(root)) clear();
  return before - tree_size;
}

std::size_t MemoryTree::KeepRecurs(MemoryNode* node, unsigned depth, unsigned x0, unsigned y0) {
  // Children of a node at `depth` span `half` keys per axis; bit 0 of the child index is x,
  // bit 1 is y (OctoMap's computeChildIdx).
  const unsigned half = 1u << (tree_depth - depth - 1);
  std::size_t deleted = 0;
  for (unsigned int i = 0; i < 8; ++i) {
    if (!nodeChildExists(node, i)) continue;
    const unsigned cx0 = x0 + ((i & 1) ? half : 0);
    const unsigned cy0 = y0 + ((i & 2) ? half : 0);
    const unsigned cx1 = cx0 + half - 1;
    const unsigned cy1 = cy0 + half - 1;
    if (cx0 >= lo_x_ && cx1 <= hi_x_ && cy0 >= lo_y_ && cy1 <= hi_y_) continue;  // inside
    if (cx1 < lo_x_ || cx0 > hi_x_ || cy1 < lo_y_ || cy0 > hi_y_) {              // outside
      deleted += DeleteChild(node, i);
      continue;
    }
    MemoryNode* child = getNodeChild(node, i);
    // Straddles the edge; half > 1 here, since a single voxel is either in or out.
    if (!nodeHasChildren(child)) expandNode(child);
    deleted += KeepRecurs(child, depth + 1, cx0, cy0);
    if (!nodeHasChildren(child)) {
      deleted += DeleteChild(node, i);
    } else {
      child->updateOccupancyChildren();
    }
  }
  return deleted;
}

std::size_t MemoryTree::DeleteChild(MemoryNode* node, unsigned int index) {
  MemoryNode* child = getNodeChild(node, index);
  const std::size_t n = CountNodes(child);
  deleteNodeRecurs(child);  // frees the subtree and its child arrays
  node->UnlinkChild(index);
  tree_size -= n;
  size_changed = true;
  return n;
}

std::size_t MemoryTree::CountNodes(const MemoryNode* node) const {
  std::size_t n = 1;
  for (unsigned int i = 0; i < 8; ++i) {
    if (nodeChildExists(node, i)) n += CountNodes(getNodeChild(node, i));
  }
  return n;
}

}  // namespace autochair::nav::perception::internal
