// Options shared by the subcommands: the input volume (file, raw layout, array), the
// iso-values and tracing configuration, the image size, and building the chosen structure.
#pragma once

#include "VolumeFile.h"

#include "isokd/CellMaskCache.h"
#include "isokd/KdTree.h"
#include "isokd/MacroCellGrid.h"
#include "isokd/Types.h"

#include <memory>
#include <string>
#include <vector>

namespace CLI
{
class App;
class Validator;
}

namespace isokd::cli
{

struct InputOptions
{
  std::string file;
  std::vector<int> dims;
  std::string type;
  std::vector<double> spacing{ 1.0, 1.0, 1.0 };
  std::vector<double> origin{ 0.0, 0.0, 0.0 };
  bool bigEndian = false;
  std::int64_t headerBytes = 0;
  io::ArraySelection array;

  void add(CLI::App& app);
  io::LoadedVolume load() const;
};

struct TraceOptions
{
  std::vector<double> iso;
  std::string method = "exact";
  std::string accel = "kdtree";
  int leaf = isokd::KdTreeOptions{}.leafSize;
  std::string split = "midpoint";
  std::string sahCost = "c";
  double hybridRatio = 0.5;
  std::vector<double> sahIso; ///< empty: the first --iso
  int gridCell = 8;
  int threads = 0;

  /// `withMethod`: the command traces with one method (verify checks them all).
  void add(CLI::App& app, bool withMethod);
  IntersectionMethod intersectionMethod() const { return parseName<IntersectionMethod>(method.c_str()); }
  Acceleration acceleration() const { return parseName<Acceleration>(accel.c_str()); }
  KdTreeOptions treeOptions() const;
};

/// Option checks with short messages (CLI11's own print the whole double range):
/// a number > 0, a number >= 0, and an iso-value list item that is not empty.
const CLI::Validator& positive();
const CLI::Validator& nonNegative();
const CLI::Validator& notEmpty();

/// "WxH" (or "N" for a square) into width and height; throws InvalidInput otherwise.
void parseImageSize(const std::string& text, int& width, int& height);

/// The structure a render traverses, owned, with its build statistics (and, for a tree, the
/// cell masks its frames share).
struct BuiltAccelerator
{
  std::unique_ptr<MacroCellGrid> grid;
  std::unique_ptr<KdTree> tree;
  std::unique_ptr<CellMaskCache> cellMasks;
  Accelerator accelerator;
  BuildStatistics statistics;
};
BuiltAccelerator buildAccelerator(const VolumeView& volume, Acceleration acceleration, const TraceOptions& options);

/// "volume.vti (256x256x128 uint8, spacing 1 1 1)" for headers of reports.
std::string describeVolume(const std::string& file, const VolumeView& volume);

} // namespace isokd::cli
