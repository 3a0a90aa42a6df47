// Reading volumes into Core's VolumeView and writing results, through VTK's readers and
// writers: .vti, .mha/.mhd, .nrrd/.nhdr, .nii/.nii.gz and headerless raw files, PNG images.
// Errors surface as isokd::InvalidInput with one readable line (VTK's own message included).
#pragma once

#include "isokd/RayCaster.h"
#include "isokd/Volume.h"
#include <glm/mat4x4.hpp>

#include <vtkAlgorithm.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include <optional>
#include <string>

namespace isokd::io
{

/// Layout of a headerless raw file (x fastest); needed only for raw input.
struct RawLayout
{
  std::array<int, 3> dimensions{ 0, 0, 0 };
  ScalarType type = ScalarType::UInt8;
  glm::dvec3 spacing{ 1.0 };
  glm::dvec3 origin{ 0.0 };
  bool bigEndian = false;
  std::int64_t headerBytes = 0;
};

/// Which point array feeds the ray caster: by name (empty: the active scalars, else the first
/// point array) and which component of a multi-component array.
struct ArraySelection
{
  std::string name;
  int component = 0;
};

/// A volume read from disk: the VTK image that owns the scalars and Core's view of them.
struct LoadedVolume
{
  vtkSmartPointer<vtkImageData> image;
  vtkSmartPointer<vtkDataArray> scalars; ///< single-component array the view points into
  VolumeView view;
  std::string arrayName;
  /// The view's axis-aligned frame to physical coordinates (the image's direction matrix).
  glm::dmat4 orientation{ 1.0 };
};

/// Reads `path`; `raw` must be given for raw files (and only then).
LoadedVolume readVolume(const std::string& path, const std::optional<RawLayout>& raw, const ArraySelection& array);

/// Writes `view` as a .vti in binary (not appended) mode, so Debian's ParaView can read it back.
void writeImageData(const std::string& path, const VolumeView& view, const std::string& arrayName);

/// Writes the image as PNG: RGB over the background, or RGBA keeping the alpha channel.
void writePng(const std::string& path, const RenderedImage& image, bool keepAlpha);

} // namespace isokd::io
