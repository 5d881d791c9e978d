#pragma once

// Internal to obstacle_memory.cc: the OctoMap tree the memory stores voxels in. Includes OctoMap,
// so keep it out of public headers.

#include <octomap/OcTreeNode.h>
#include <octomap/OccupancyOcTreeBase.h>

#include <cstddef>
#include <string>

namespace autochair::nav::perception::internal {

// An OctoMap occupancy node that lets its tree unlink a child. OctoMap 1.9's deleteNodeChild()
// deletes only the child object and leaks (and in debug asserts on) its subtree, so deleting whole
// subtrees, which the rolling window needs, takes a node type that can drop the pointer itself.
class MemoryNode : public octomap::OcTreeNode {
 public:
  void UnlinkChild(unsigned int index) { children[index] = nullptr; }
};

// OctoMap's occupancy octree (the same as octomap::OcTree) plus deletion of everything outside a
// square window in x and y.
class MemoryTree : public octomap::OccupancyOcTreeBase<MemoryNode> {
 public:
  explicit MemoryTree(double resolution) : OccupancyOcTreeBase<MemoryNode>(resolution) {}
  MemoryTree* create() const override { return new MemoryTree(resolution); }
  std::string getTreeType() const override { return "OcTree"; }

  // Deletes every node whose cube lies outside the voxel key range [lo, hi] (inclusive) in x and
  // y; pruned leaves that straddle the edge are split first. Returns the number of nodes deleted.
  // Visits only the nodes along the window's edge and those outside it.
  std::size_t KeepOnlyXY(unsigned lo_x, unsigned hi_x, unsigned lo_y, unsigned hi_y);

 private:
  std::size_t KeepRecurs(MemoryNode* node, unsigned depth, unsigned x0, unsigned y0);
  std::size_t DeleteChild(MemoryNode* node, unsigned int index);
  std::size_t CountNodes(const MemoryNode* node) const;

  unsigned lo_x_ = 0, hi_x_ = 0, lo_y_ = 0, hi_y_ = 0;
};

}  // namespace autochair::nav::perception::internal
