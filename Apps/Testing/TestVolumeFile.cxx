// File IO: every supported format reads back what was written, and bad files give one-line
// InvalidInput messages.
#include "TestVolumes.h"

#include "VolumeFile.h"

#include "isokd/RayCaster.h"

#include <glm/matrix.hpp>
#include <vtkImageData.h>

#include <vtkFloatArray.h>
#include <vtkMetaImageWriter.h>
#include <vtkNIFTIImageWriter.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataWriter.h>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace
{
using namespace isokd;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name)
{
  const fs::path dir = fs::temp_directory_path() / ("isokd-io-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

void expectSameVolume(const VolumeView& a, const VolumeView& b)
{
  EXPECT_EQ(a.dimensions, b.dimensions);
  EXPECT_EQ(a.type, b.type);
  for (int n = 0; n < 3; ++n)
  {
    EXPECT_NEAR(a.spacing[n], b.spacing[n], 1e-6);
    EXPECT_NEAR(a.origin[n], b.origin[n], 1e-6);
  }
  ASSERT_EQ(a.byteSize(), b.byteSize());
  EXPECT_EQ(std::memcmp(a.scalars, b.scalars, a.byteSize()), 0);
}

template<class T>
class VtiRoundTrip : public ::testing::Test
{
};
TYPED_TEST_SUITE(VtiRoundTrip, isokd::testing::AllScalarTypes);

TYPED_TEST(VtiRoundTrip, EveryScalarType)
{
  auto v = isokd::testing::randomVolume<TypeParam>({ 7, 5, 4 }, 3);
  v.view.spacing = glm::dvec3(0.5, 2.0, 1.25);
  v.view.origin = glm::dvec3(-3.0, 1.0, 7.5);
  const std::string path = scratch(std::string("rt_") + nameOf(v.view.type) + ".vti").string();
  io::writeImageData(path, v.view, "values");
  const io::LoadedVolume back = io::readVolume(path, std::nullopt, {});
  expectSameVolume(v.view, back.view);
  EXPECT_EQ(back.arrayName, "values");
}

void writeBinaryVti(vtkImageData* image, const std::string& path)
{
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(path.c_str());
  writer->SetDataModeToBinary();
  ASSERT_EQ(writer->Write(), 1);
}

vtkSmartPointer<vtkImageData> toVtk(const VolumeView& view)
{
  const std::string path = scratch("tmp.vti").string();
  io::writeImageData(path, view, "density");
  return io::readVolume(path, std::nullopt, {}).image;
}

TEST(VolumeFile, MetaImageAndNifti)
{
  auto v = isokd::testing::randomVolume<std::int16_t>({ 9, 6, 5 }, 8);
  v.view.spacing = glm::dvec3(0.7, 0.7, 2.0);
  vtkSmartPointer<vtkImageData> image = toVtk(v.view);
  const std::string mha = scratch("v.mha").string();
  vtkNew<vtkMetaImageWriter> meta;
  meta->SetInputData(image);
  meta->SetFileName(mha.c_str());
  meta->SetCompression(false);
  meta->Write();
  expectSameVolume(v.view, io::readVolume(mha, std::nullopt, {}).view);

  const std::string nii = scratch("v.nii.gz").string();
  vtkNew<vtkNIFTIImageWriter> nifti;
  nifti->SetInputData(image);
  nifti->SetFileName(nii.c_str());
  nifti->Write();
  const io::LoadedVolume fromNifti = io::readVolume(nii, std::nullopt, {});
  EXPECT_EQ(fromNifti.view.dimensions, v.view.dimensions);
  EXPECT_EQ(std::memcmp(fromNifti.view.scalars, v.view.scalars, v.view.byteSize()), 0);
}

TEST(VolumeFile, RawAndNrrd)
{
  auto v = isokd::testing::randomVolume<std::uint16_t>({ 6, 4, 3 }, 4);
  const std::string raw = scratch("v.raw").string();
  {
    std::ofstream out(raw, std::ios::binary);
    const char header[16] = "0123456789abcde";
    out.write(header, 16);
    out.write(static_cast<const char*>(v.view.scalars), std::streamsize(v.view.byteSize()));
  }
  io::RawLayout layout;
  layout.dimensions = { 6, 4, 3 };
  layout.type = ScalarType::UInt16;
  layout.headerBytes = 16;
  layout.spacing = glm::dvec3(1.0, 2.0, 3.0);
  const io::LoadedVolume back = io::readVolume(raw, layout, {});
  v.view.spacing = layout.spacing;
  expectSameVolume(v.view, back.view);

  // A detached NRRD header describing the same bytes (without the 16 header bytes: VTK's
  // reader refuses "byte skip"). ParaView 5.11's vtkNrrdReader takes the first of three axes
  // as vector components, so the scalar volume is written with a leading axis of size 1.
  const std::string plain = scratch("plain.raw").string();
  std::ofstream(plain, std::ios::binary)
    .write(static_cast<const char*>(v.view.scalars), std::streamsize(v.view.byteSize()));
  const std::string nhdr = scratch("v.nhdr").string();
  {
    std::ofstream out(nhdr);
    out << "NRRD0004\ntype: uint16\ndimension: 4\nsizes: 1 6 4 3\nspacings: nan 1 2 3\nencoding: raw\n"
        << "endian: little\ndata file: plain.raw\n\n";
  }
  const io::LoadedVolume fromNrrd = io::readVolume(nhdr, std::nullopt, {});
  EXPECT_EQ(fromNrrd.view.dimensions, v.view.dimensions);
  EXPECT_EQ(fromNrrd.view.type, ScalarType::UInt16);
  EXPECT_EQ(std::memcmp(fromNrrd.view.scalars, v.view.scalars, v.view.byteSize()), 0);
}

TEST(VolumeFile, MultiComponentArraysUseTheChosenComponent)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(3, 3, 3);
  vtkNew<vtkFloatArray> vectors;
  vectors->SetName("velocity");
  vectors->SetNumberOfComponents(3);
  vectors->SetNumberOfTuples(27);
  for (vtkIdType n = 0; n < 27; ++n)
  {
    vectors->SetTuple3(n, double(n), 100.0 + n, -double(n));
  }
  image->GetPointData()->AddArray(vectors);
  const std::string path = scratch("vectors.vti").string();
  writeBinaryVti(image, path);
  const io::LoadedVolume v = io::readVolume(path, std::nullopt, { "velocity", 1 });
  EXPECT_EQ(static_cast<const float*>(v.view.scalars)[5], 105.0f);
  try
  {
    io::readVolume(path, std::nullopt, { "velocity", 3 });
    FAIL() << "component 3 of a 3-component array must be refused";
  }
  catch (const InvalidInput& e)
  {
    EXPECT_NE(std::string(e.what()).find("has 3 component(s)"), std::string::npos) << e.what();
  }
}

std::string errorOf(const std::string& path, const std::optional<io::RawLayout>& raw = std::nullopt)
{
  try
  {
    io::readVolume(path, raw, {});
  }
  catch (const InvalidInput& e)
  {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    return message;
  }
  return "(no error)";
}

TEST(VolumeFile, BadFilesGiveOneLineErrors)
{
  EXPECT_NE(errorOf("/no/such/file.vti").find("no such file"), std::string::npos);
  const std::string garbage = scratch("garbage.vti").string();
  std::ofstream(garbage) << "this is not XML";
  EXPECT_NE(errorOf(garbage).find("cannot read"), std::string::npos) << errorOf(garbage);
  const std::string badMeta = scratch("garbage.mha").string();
  std::ofstream(badMeta) << "nonsense";
  EXPECT_NE(errorOf(badMeta).find("cannot read"), std::string::npos) << errorOf(badMeta);

  // A 2-D image (one slice) cannot be ray cast.
  auto slice = isokd::testing::randomVolume<float>({ 5, 5, 2 }, 1);
  vtkSmartPointer<vtkImageData> image = toVtk(slice.view);
  image->SetDimensions(5, 5, 1);
  image->GetPointData()->GetScalars()->SetNumberOfTuples(25);
  const std::string flat = scratch("flat.vti").string();
  writeBinaryVti(image, flat);
  EXPECT_NE(errorOf(flat).find("along axis z"), std::string::npos) << errorOf(flat);
}
} // namespace

namespace
{
using namespace isokd;

TEST(VolumeFile, DirectionMatrixPlacesTheVolumeAsTheEquivalentAxisAlignedOne)
{
  // Marschner-Lobb with a direction matrix turning x into y (90 degrees about z) about its
  // origin, against the same samples laid out axis-aligned: v'(i', j', k) = v(j', ny-1-i', k)
  // at origin (o.x - s.y (ny-1), o.y, o.z), spacing (s.y, s.x, s.z). Traced in the image's own
  // frame through the orientation, the picture must be the axis-aligned one's.
  const io::LoadedVolume ml = io::readVolume(ISOKD_DATA_DIR "/marschner_lobb.vti", std::nullopt, {});
  vtkNew<vtkImageData> oriented;
  oriented->DeepCopy(ml.image);
  oriented->SetOrigin(0.3, -0.2, 0.1);
  oriented->SetSpacing(0.02, 0.03, 0.025);
  oriented->SetDirectionMatrix(0, -1, 0, 1, 0, 0, 0, 0, 1);
  const fs::path path = scratch("oriented.vti");
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(oriented);
  writer->SetFileName(path.c_str());
  ASSERT_EQ(1, writer->Write());
  const io::LoadedVolume read = io::readVolume(path.string(), std::nullopt, {});
  const glm::dmat4 expected(glm::dvec4(0, 1, 0, 0), glm::dvec4(-1, 0, 0, 0), glm::dvec4(0, 0, 1, 0),
    glm::dvec4(0.3 - 0.2, -0.2 - 0.3, 0, 1)); // columns; q -> R (q - o) + o
  for (int c = 0; c < 4; ++c)
  {
    for (int r = 0; r < 4; ++r)
    {
      EXPECT_NEAR(expected[c][r], read.orientation[c][r], 1e-12) << c << "," << r;
    }
  }

  const auto dims = read.view.dimensions;
  isokd::testing::OwnedVolume<float> aligned(
    { dims[1], dims[0], dims[2] }, glm::dvec3(0.03, 0.02, 0.025), glm::dvec3(0.3 - 0.03 * (dims[1] - 1), -0.2, 0.1));
  ASSERT_EQ(ScalarType::Float32, read.view.type);
  const float* v = static_cast<const float*>(read.view.scalars);
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[0]; ++j)
      for (int i = 0; i < dims[1]; ++i)
        aligned.at(i, j, k) = v[j + std::size_t(dims[0]) * ((dims[1] - 1 - i) + std::size_t(dims[1]) * k)];

  Camera camera;
  camera.resetToBounds(aligned.view.boundsMin(), aligned.view.boundsMax());
  camera.elevation(25);
  camera.azimuth(40);
  camera.orthogonalizeViewUp();
  RenderSettings settings;
  settings.width = settings.height = 160;
  settings.surfaces.push_back({ 0.5, glm::dvec3(0.9, 0.8, 0.7) });
  const KdTree alignedTree(aligned.view, KdTreeOptions{});
  const RenderResult reference =
    render(aligned.view, { Acceleration::KdTree, nullptr, &alignedTree }, camera, settings);
  settings.scene.worldToVolume = glm::inverse(read.orientation);
  const KdTree tree(read.view, KdTreeOptions{});
  const RenderResult placed = render(read.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings);
  int strong = 0;
  for (std::size_t n = 0; n < reference.image.rgba.size(); ++n)
  {
    strong += std::abs(int(reference.image.rgba[n]) - int(placed.image.rgba[n])) > 2;
  }
  EXPECT_GT(reference.statistics.hits, settings.width * settings.height / 10);
  EXPECT_NEAR(double(reference.statistics.hits), double(placed.statistics.hits), 0.002 * reference.statistics.rays);
  EXPECT_LE(strong, int(reference.image.rgba.size() / 1000));
}
} // namespace
