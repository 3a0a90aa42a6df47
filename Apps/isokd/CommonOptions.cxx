// Registration and interpretation of the shared options.
#include "CommonOptions.h"

#include "ProgressLine.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <sstream>

namespace isokd::cli
{

void InputOptions::add(CLI::App& app)
{
  app.add_option("file", file, "volume: .vti .mha .mhd .nrrd .nhdr .nii .nii.gz, or raw with --dims/--type")
    ->required();
  app.add_option("--dims", dims, "raw input: points along x,y,z")->delimiter(',')->expected(3);
  app.add_option("--type", type, "raw input: int8 uint8 int16 uint16 int32 uint32 float double");
  app.add_option("--spacing", spacing, "raw input: spacing x,y,z")->delimiter(',')->expected(3)->capture_default_str();
  app.add_option("--origin", origin, "raw input: origin x,y,z")->delimiter(',')->expected(3)->capture_default_str();
  app.add_flag("--big-endian", bigEndian, "raw input: multi-byte values are big-endian");
  app.add_option("--header-bytes", headerBytes, "raw input: bytes to skip at the start")->capture_default_str();
  app.add_option("--array", array.name, "point array to render (default: the active scalars)");
  app.add_option("--component", array.component, "component of a multi-component array")->capture_default_str();
}

io::LoadedVolume InputOptions::load() const
{
  std::optional<io::RawLayout> raw;
  if (!dims.empty() || !type.empty())
  {
    if (dims.size() != 3 || type.empty())
    {
      throw InvalidInput("raw input needs both --dims X,Y,Z and --type");
    }
    io::RawLayout layout;
    layout.dimensions = { dims[0], dims[1], dims[2] };
    layout.type = parseName<ScalarType>(type);
    layout.spacing = glm::dvec3(spacing[0], spacing[1], spacing[2]);
    layout.origin = glm::dvec3(origin[0], origin[1], origin[2]);
    layout.bigEndian = bigEndian;
    layout.headerBytes = headerBytes;
    if (headerBytes < 0)
    {
      throw InvalidInput("--header-bytes must not be negative");
    }
    raw = layout;
  }
  return io::readVolume(file, raw, array);
}

void TraceOptions::add(CLI::App& app, bool withMethod)
{
  app.add_option("--iso", iso, "iso-value; repeat (or separate with commas) for several surfaces")
    ->required()
    ->delimiter(',')
    ->check(notEmpty())
    ->allow_extra_args(false);
  if (withMethod)
  {
    app.add_option("--method", method, "cell intersection: exact, neubauer, linear or midpoint")
      ->check(CLI::IsMember(namesOf<IntersectionMethod>()))
      ->capture_default_str();
    app.add_option("--accel", accel, "cell finding: kdtree (midpoint min/max kD-tree), grid (macro cells) or none")
      ->check(CLI::IsMember(namesOf<Acceleration>()))
      ->capture_default_str();
  }
  app.add_option("--leaf", leaf, "kD-tree leaf size: a node with no extent above N cells is a leaf")
    ->check(positive())
    ->capture_default_str();
  app.add_option("--split", split, "kD-tree splits: midpoint, sah (surface area heuristic) or hybrid")
    ->check(CLI::IsMember(namesOf<SplitPolicy>()))
    ->capture_default_str();
  app.add_option("--sah-cost", sahCost, "SAH cost formula of Schilling 2009: a, b or c")
    ->check(CLI::IsMember(namesOf<SahCost>()))
    ->capture_default_str();
  app.add_option("--hybrid-ratio", hybridRatio, "hybrid tree: switch to midpoint splits once SA/cells >= R")
    ->check(CLI::Range(0.0, 1.0))
    ->capture_default_str();
  app.add_option("--sah-iso", sahIso, "iso-value the SAH/hybrid splits are tuned to (default: the first --iso)")
    ->expected(1);
  app.add_option("--grid-cell", gridCell, "macro-cell edge of the uniform grid, in cells")
    ->check(positive())
    ->capture_default_str();
  app.add_option("--threads", threads, "OpenMP threads (0: all; more than max(256, processors) are capped there)")
    ->check(nonNegative())
    ->capture_default_str();
}

namespace
{
CLI::Validator numberCheck(bool allowZero)
{
  return CLI::Validator(
    [allowZero](std::string& text)
    {
      double value = 0.0;
      std::istringstream in(text);
      in >> value;
      const bool number = !in.fail() && in.eof() && std::isfinite(value);
      if (!number || value < 0.0 || (value == 0.0 && !allowZero))
      {
        return std::string("must be a ") + (allowZero ? "non-negative" : "positive") + " number, got '" + text + "'";
      }
      return std::string();
    },
    allowZero ? "NONNEGATIVE" : "POSITIVE");
}
} // namespace

const CLI::Validator& positive()
{
  static const CLI::Validator check = numberCheck(false);
  return check;
}

const CLI::Validator& nonNegative()
{
  static const CLI::Validator check = numberCheck(true);
  return check;
}

const CLI::Validator& notEmpty()
{
  static const CLI::Validator check(
    [](std::string& text) { return text.empty() ? std::string("an empty value is not a number") : std::string(); }, "");
  return check;
}

void parseImageSize(const std::string& text, int& width, int& height)
{
  std::istringstream in(text);
  char x = 0;
  if (!(in >> width))
  {
    throw InvalidInput("--size expects WxH, got '" + text + "'");
  }
  height = width;
  if (in >> x)
  {
    if ((x != 'x' && x != 'X') || !(in >> height))
    {
      throw InvalidInput("--size expects WxH, got '" + text + "'");
    }
  }
  std::string rest;
  if ((in >> rest) || width < 1 || height < 1 || width > 32768 || height > 32768)
  {
    throw InvalidInput("--size expects WxH with 1..32768 pixels per side, got '" + text + "'");
  }
}

KdTreeOptions TraceOptions::treeOptions() const
{
  KdTreeOptions o;
  o.policy = parseName<SplitPolicy>(split.c_str());
  o.leafSize = leaf;
  o.sahCost = parseName<SahCost>(sahCost.c_str());
  o.hybridRatio = hybridRatio;
  o.isoValue = !sahIso.empty() ? sahIso.front() : (iso.empty() ? 0.0 : iso.front());
  o.threads = threads;
  return o;
}

BuiltAccelerator buildAccelerator(const VolumeView& volume, Acceleration acceleration, const TraceOptions& options)
{
  BuiltAccelerator built;
  built.accelerator.acceleration = acceleration;
  if (acceleration == Acceleration::KdTree)
  {
    ProgressLine progress("building kD-tree");
    KdTreeOptions treeOptions = options.treeOptions();
    treeOptions.progress = progress.callback();
    built.tree = std::make_unique<KdTree>(volume, treeOptions);
    built.accelerator.tree = built.tree.get();
    built.cellMasks = std::make_unique<CellMaskCache>();
    built.accelerator.cellMasks = built.cellMasks.get();
    built.statistics = built.tree->statistics();
  }
  else if (acceleration == Acceleration::UniformGrid)
  {
    built.grid = std::make_unique<MacroCellGrid>(volume, options.gridCell, options.threads);
    built.accelerator.grid = built.grid.get();
    built.statistics = built.grid->statistics();
  }
  return built;
}

std::string describeVolume(const std::string& file, const VolumeView& volume)
{
  std::ostringstream out;
  out << file << " (" << volume.dimensions[0] << "x" << volume.dimensions[1] << "x" << volume.dimensions[2] << " "
      << nameOf(volume.type) << ", spacing " << volume.spacing.x << " " << volume.spacing.y << " " << volume.spacing.z
      << ")";
  return out.str();
}

} // namespace isokd::cli
