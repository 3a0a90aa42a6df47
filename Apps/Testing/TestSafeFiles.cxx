// Files the tool must never lose or misread: an output that is an input, writes that fail
// midway (the previous file stays), truncated raw-appended .vti files and extents that cannot
// be allocated (refused with one line instead of zeros or an abort inside VTK).
#include "DeclaredSize.h"
#include "SafeOutput.h"
#include "VolumeFile.h"

#include "isokd/RayCaster.h"

#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataWriter.h>

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

namespace
{
using namespace isokd;
namespace fs = std::filesystem;

fs::path freshFolder(const std::string& name)
{
  const fs::path dir = fs::temp_directory_path() / ("isokd-safe-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string contents(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  return { std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>() };
}

std::size_t entries(const fs::path& dir)
{
  return std::size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

RenderedImage noise(int width, int height, unsigned seed)
{
  RenderedImage image;
  image.width = width;
  image.height = height;
  image.rgba.resize(std::size_t(4) * width * height);
  for (std::size_t n = 0; n < image.rgba.size(); ++n)
  {
    seed = seed * 1664525u + 1013904223u;
    image.rgba[n] = std::uint8_t(seed >> 24);
  }
  return image;
}

/// Files larger than `bytes` cannot be written while alive (as on a full disk: writes fail
/// with EFBIG instead of the process getting SIGXFSZ).
class FileSizeLimit
{
public:
  explicit FileSizeLimit(rlim_t bytes)
  {
    ::getrlimit(RLIMIT_FSIZE, &previous_);
    previousHandler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = previous_;
    limit.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit()
  {
    ::setrlimit(RLIMIT_FSIZE, &previous_);
    std::signal(SIGXFSZ, previousHandler_);
  }

private:
  rlimit previous_{};
  void (*previousHandler_)(int) = SIG_DFL;
};

TEST(SafeFiles, AnOutputThatIsAnInputIsRefusedWhateverItsSpelling)
{
  const fs::path dir = freshFolder("same");
  const fs::path input = dir / "copy.vti";
  std::ofstream(input) << "volume";
  fs::create_directories(dir / "sub");
  fs::create_hard_link(input, dir / "link.vti");
  for (const fs::path& output : { input, dir / "sub" / ".." / "copy.vti", dir / "link.vti" })
  {
    EXPECT_THROW(io::refuseOutputThatIsAnInput(output.string(), { "", input.string() }), InvalidInput) << output;
  }
  EXPECT_NO_THROW(io::refuseOutputThatIsAnInput((dir / "out.png").string(), { input.string() }));
  std::ofstream(dir / "other.png") << "image";
  EXPECT_NO_THROW(io::refuseOutputThatIsAnInput((dir / "other.png").string(), { input.string(), "30,30" }));
  EXPECT_EQ(contents(input), "volume");
}

TEST(SafeFiles, AFailedWriteLeavesThePreviousFileAndNoTemporary)
{
  const fs::path dir = freshFolder("failed");
  const fs::path png = dir / "image.png", vti = dir / "volume.vti";
  io::writePng(png.string(), noise(64, 64, 1), false);
  std::vector<float> values(32 * 32 * 32);
  for (std::size_t n = 0; n < values.size(); ++n)
  {
    values[n] = float((n * 7919) % 1013); // hardly compressible
  }
  VolumeView view;
  view.scalars = values.data();
  view.dimensions = { 32, 32, 32 };
  io::writeImageData(vti.string(), view, "density");
  const std::string pngBefore = contents(png), vtiBefore = contents(vti);
  ASSERT_GT(pngBefore.size(), 4096u);
  ASSERT_GT(vtiBefore.size(), 4096u);
  {
    const FileSizeLimit limit(2048);
    // Before the writes went through a temporary file, each of these truncated the old file.
    EXPECT_THROW(io::writePng(png.string(), noise(64, 64, 2), false), InvalidInput);
    EXPECT_THROW(io::writeImageData(vti.string(), view, "other"), InvalidInput);
  }
  EXPECT_EQ(contents(png), pngBefore);
  EXPECT_EQ(contents(vti), vtiBefore);
  EXPECT_EQ(entries(dir), 2u); // no temporary file left behind
  // A write that succeeds replaces the file whole and keeps its mode.
  fs::permissions(png, fs::perms(0640));
  io::writePng(png.string(), noise(64, 64, 3), false);
  EXPECT_NE(contents(png), pngBefore);
  EXPECT_EQ(fs::status(png).permissions() & fs::perms::mask, fs::perms(0640));
  EXPECT_EQ(entries(dir), 2u);
}

TEST(SafeFiles, NewFilesGetTheUmaskMode)
{
  const fs::path dir = freshFolder("mode");
  const mode_t previous = ::umask(022);
  io::writeFileAtomically((dir / "a.txt").string(), "text");
  ::umask(previous);
  EXPECT_EQ(fs::status(dir / "a.txt").permissions() & fs::perms::mask, fs::perms(0644));
  EXPECT_EQ(contents(dir / "a.txt"), "text");
  EXPECT_THROW(io::writeFileAtomically((dir / "no" / "such" / "folder.txt").string(), "x"), InvalidInput);
}

/// A 24^3 float volume written as raw appended data (compressed or not, 32- or 64-bit headers).
fs::path appendedVti(const fs::path& dir, bool compressed, bool header64)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(24, 24, 24);
  vtkNew<vtkFloatArray> values;
  values->SetName("density");
  values->SetNumberOfTuples(24 * 24 * 24);
  for (vtkIdType n = 0; n < values->GetNumberOfTuples(); ++n)
  {
    values->SetValue(n, float((n * 7919) % 1013) / 1013.0f); // hardly compressible
  }
  image->GetPointData()->SetScalars(values);
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(image);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  if (!compressed)
  {
    writer->SetCompressorTypeToNone();
  }
  if (header64)
  {
    writer->SetHeaderTypeToUInt64();
  }
  const fs::path path = dir / (std::string(compressed ? "z" : "raw") + (header64 ? "64" : "32") + ".vti");
  writer->SetFileName(path.c_str());
  writer->Write();
  return path;
}

TEST(SafeFiles, TruncatedRawAppendedVtiIsRefused)
{
  const fs::path dir = freshFolder("truncated");
  for (const bool compressed : { false, true })
  {
    for (const bool header64 : { false, true })
    {
      const fs::path whole = appendedVti(dir, compressed, header64);
      const std::uintmax_t size = fs::file_size(whole);
      const std::uintmax_t end = io::appendedDataEnd(whole.string());
      // The data ends where the closing tags begin.
      EXPECT_GT(end, size / 2);
      EXPECT_LE(end, size);
      EXPECT_NO_THROW(io::readVolume(whole.string(), std::nullopt, {})) << whole;
      const std::string bytes = contents(whole);
      for (const std::uintmax_t cut : { size / 2, end - 1, std::uintmax_t(bytes.find("_") + 3) })
      {
        const fs::path part = dir / "part.vti";
        std::ofstream(part, std::ios::binary).write(bytes.data(), std::streamsize(cut));
        // VTK's reader once filled the missing bytes with zeros and reported no error.
        EXPECT_THROW(io::readVolume(part.string(), std::nullopt, {}), InvalidInput) << whole << " cut at " << cut;
      }
    }
  }
}

TEST(SafeFiles, AnExtentThatCannotBeAllocatedIsRefusedBeforeReading)
{
  // VTK's reader aborted the process allocating this extent's points.
  const fs::path path = freshFolder("extent") / "huge.vti";
  std::ofstream(path) << R"(<?xml version="1.0"?>
<VTKFile type="ImageData" version="0.1" byte_order="LittleEndian" header_type="UInt32">
  <ImageData WholeExtent="0 2147483646 0 31 0 31" Origin="0 0 0" Spacing="1 1 1">
  <Piece Extent="0 2147483646 0 31 0 31">
    <PointData Scalars="density">
      <DataArray type="Float32" Name="density" format="ascii">0 1 2 3</DataArray>
    </PointData>
  </Piece>
  </ImageData>
</VTKFile>
)";
  try
  {
    io::readVolume(path.string(), std::nullopt, {});
    FAIL() << "no error";
  }
  catch (const InvalidInput& e)
  {
    EXPECT_NE(std::string(e.what()).find("declares 2147483647x32x32 points"), std::string::npos) << e.what();
  }
}

} // namespace
