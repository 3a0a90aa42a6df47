// Min/max kD-trees over the cells of a volume. Every node stores the conservative min/max of
// the scalars below it, so any tree serves every iso-value: traversal descends only into
// children whose range holds an iso-value. The trees differ only in where they split:
//  - Midpoint: the centre of the largest extent, in whole leaves (the implicit kD-tree of Wald
//    et al., "Faster Isosurface Ray Tracing using Implicit KD-Trees", IEEE TVCG 2005, whose
//    power-of-two grid puts every split on a multiple of the leaf size);
//  - SurfaceAreaHeuristic: the plane of least cost, the "surface area" of a box being the
//    number of its cells that hold one chosen iso-value (Schilling 2009, after Havran 2000);
//  - Hybrid: SAH splits until a node is dense in surface cells, midpoint splits below.
//
// Layout (after pbrt's 8-byte kd-tree nodes): depth-first order, the left child right after
// its parent, the right child at a relative offset (16 bits; the few larger offsets, near the
// root, go through a side table); the split is an integer cell boundary; the value range is
// two 16-bit levels of the volume's range (ValueLevels: exact for 8/16-bit data).
#pragma once

#include "isokd/Statistics.h"
#include "isokd/ValueInterval.h"
#include "isokd/Volume.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace isokd
{

struct KdNode
{
  /// Right-child links from this value on index the tree's far-offset table.
  static constexpr std::uint16_t FarLink = 0x8000;
  /// Split planes have 14 bits: volumes up to this many points per axis.
  static constexpr int MaxPoints = 1 << 14;

  std::uint16_t low, high;    ///< ValueLevels of the min and max below (low > high: no finite value)
  std::uint16_t axisAndSplit; ///< split axis in the low 2 bits (3 marks a leaf), split plane above
  std::uint16_t link;         ///< right child offset below FarLink, else FarLink + far-table index

  bool isLeaf() const { return (axisAndSplit & 3u) == 3u; }
  int axis() const { return int(axisAndSplit & 3u); }
  int split() const { return int(axisAndSplit >> 2); }
  /// Whether the node's range may hold one of the iso-values (as ValueLevels queries).
  bool holdsAny(const LevelQuery* iso, int count) const
  {
    for (int n = 0; n < count; ++n)
    {
      if (low <= iso[n].low && iso[n].high <= high)
      {
        return true;
      }
    }
    return false;
  }
};
static_assert(sizeof(KdNode) == 8, "kD-tree nodes are 8 bytes");

/// How interior nodes choose their split plane. The values are stored with trees
/// (vtkIsoKdTreeFieldData) and are vtkIsoKdTreeFilter's constants (checked there).
enum class SplitPolicy
{
  Midpoint,             ///< centre of the node's largest extent in whole leaves (the implicit kD-tree of Wald et al.)
  SurfaceAreaHeuristic, ///< least-cost plane for one iso-value, every plane of every axis evaluated
  Hybrid                ///< SAH until SA/cells reaches `hybridRatio`, then midpoint
};
template<>
struct EnumTable<SplitPolicy>
{
  static constexpr const char* kind = "split policy";
  static constexpr EnumEntry<SplitPolicy> entries[] = { { SplitPolicy::Midpoint, "midpoint", "Midpoint" },
    { SplitPolicy::SurfaceAreaHeuristic, "sah", "Surface Area Heuristic" },
    { SplitPolicy::Hybrid, "hybrid", "Hybrid" } };
};

/// Schilling (2009)'s three SAH cost formulas (SA = iso cells, cells = all cells of a box; l, r, p =
/// left child, right child, parent):
///  A: maximise [SA_l (SA_l / cells_l) + SA_r (SA_r / cells_r)] / SA_p
///  B: maximise [SA_l / cells_l + SA_r / cells_r] / cells_p
///  C: minimise [SA_l (cells_l / cells_p) + SA_r (cells_r / cells_p)] / SA_p   (the default)
enum class SahCost
{
  A,
  B,
  C
};

template<>
struct EnumTable<SahCost>
{
  static constexpr const char* kind = "SAH cost formula";
  static constexpr EnumEntry<SahCost> entries[] = { { SahCost::A, "a", "a: maximise SA^2/cells" },
    { SahCost::B, "b", "b: maximise SA/cells" }, { SahCost::C, "c", "c: minimise SA x cells fraction" } };
};

struct KdTreeOptions
{
  SplitPolicy policy = SplitPolicy::Midpoint;
  /// A node becomes a leaf once its largest extent is at most this many cells (Schilling 2009: 4 or
  /// 8). 8 by default: an eighth of the nodes of 4, while the packets still skip empty space
  /// at 4x4x4 cells, walking a leaf as its blocks (LeafCells.h).
  int leafSize = 8;
  /// The iso-value the SAH and hybrid trees tune their splits to (the tree still answers all).
  double isoValue = 0.0;
  SahCost sahCost = SahCost::C;
  /// Hybrid: a node whose SA/cells is at least this continues with midpoint splits (the
  /// default is the best of the hybrid sweep in bench/); towards 0 the tree becomes the midpoint tree.
  double hybridRatio = 0.5;
  int threads = 0;
  /// Called with the fraction done (0..1), non-decreasing, one thread at a time; may be empty.
  std::function<void(double)> progress;
};

class KdTree
{
public:
  /// Deepest tree built or accepted from storage; deeper nodes become leaves (Schilling 2009
  /// reports SAH trees of depth 311).
  static constexpr int MaxDepth = 400;

  KdTree();
  /// Builds the tree; throws InvalidInput on a bad volume, more than KdNode::MaxPoints points
  /// on an axis, leafSize < 1, a non-finite isoValue or hybridRatio for the SAH/hybrid policies.
  KdTree(const VolumeView& volume, const KdTreeOptions& options);

  /// Everything a tree is made of, as stored beside a volume (e.g. vtkImageData field data).
  struct Stored
  {
    std::vector<KdNode> nodes;
    std::vector<std::uint32_t> farOffsets;
    ValueLevels levels;
    int leafSize = 0;
    SplitPolicy policy = SplitPolicy::Midpoint;
  };
  /// A tree from stored parts, for a volume of `cells`. Checks the structure: every split
  /// inside its node's box, child links consistent with the depth-first layout, every node used
  /// once, depth <= MaxDepth, valid levels; throws InvalidInput otherwise. The ranges are taken
  /// as stored: pair them with scalarFingerprint().
  static KdTree fromStored(Stored stored, const CellBox& cells);
  Stored stored() const { return { nodes_, farOffsets_, levels_, leafSize_, policy_ }; }

  const std::vector<KdNode>& nodes() const { return nodes_; }
  const std::vector<std::uint32_t>& farOffsets() const { return farOffsets_; }
  /// The scale of the nodes' 16-bit value levels.
  const ValueLevels& levels() const { return levels_; }
  /// Index of the right child of interior node `n`.
  std::uint32_t rightChild(std::uint32_t n) const
  {
    return n + rightOffset(nodes_[n], farOffsets_.data(), farOffsets_.size());
  }
  /// The offset from an interior node to its right child: its link, or the entry of the far
  /// table that the link names; 0 when that entry does not exist.
  static std::uint32_t rightOffset(const KdNode& node, const std::uint32_t* farOffsets, std::size_t farCount)
  {
    if (node.link < KdNode::FarLink)
    {
      return node.link;
    }
    const std::size_t entry = node.link - KdNode::FarLink;
    return entry < farCount ? farOffsets[entry] : 0;
  }
  const CellBox& rootBox() const { return root_; }
  int leafSize() const { return leafSize_; }
  const BuildStatistics& statistics() const { return statistics_; }
  SplitPolicy policy() const { return policy_; }
  bool empty() const { return nodes_.empty(); }

  /// Distinct for every tree built or read from storage (copies share it): what CellMaskCache
  /// keys its masks on.
  std::uint64_t id() const { return id_; }

  /// The child boxes of an interior node's box.
  static void splitBox(const CellBox& box, const KdNode& node, CellBox& left, CellBox& right)
  {
    left = right = box;
    left.hi[node.axis()] = node.split();
    right.lo[node.axis()] = node.split();
  }

private:
  std::vector<KdNode> nodes_;
  std::vector<std::uint32_t> farOffsets_;
  ValueLevels levels_;
  CellBox root_;
  int leafSize_ = 0;
  SplitPolicy policy_ = SplitPolicy::Midpoint;
  BuildStatistics statistics_;
  std::uint64_t id_ = 0;
};

/// A 64-bit fingerprint of the volume's dimensions, type and scalar bytes, so a stored tree
/// is only used with the scalars it was built from.
std::uint64_t scalarFingerprint(const VolumeView& volume);

/// A 64-bit checksum of a stored tree's parts (nodes, far offsets, levels, leaf size, policy)
/// and the fingerprint of its scalars: computed when a tree is stored and compared when it is
/// read back, so edited or swapped tree arrays are refused instead of skipping surfaces.
std::uint64_t storedTreeChecksum(const KdTree::Stored& stored, std::uint64_t scalarFingerprint);

} // namespace isokd
