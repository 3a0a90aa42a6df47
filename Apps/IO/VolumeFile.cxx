// VTK readers and writers behind isokd::io: format chosen by file extension, errors turned
// into one-line InvalidInput messages that carry VTK's own reason.
#include "VolumeFile.h"

#include "DeclaredSize.h"
#include "SafeOutput.h"

#include "vtkIsoScalarView.h"

#include <vtkCommand.h>
#include <vtkImageReader2.h>
#include <vtkMatrix3x3.h>
#include <vtkMetaImageReader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkNrrdReader.h>
#include <vtkOutputWindow.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLImageDataWriter.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <iostream>

namespace isokd::io
{

namespace
{
/// Collects the first error a VTK object reports instead of letting it print to the terminal.
class ErrorCapture : public vtkCommand
{
public:
  static ErrorCapture* New() { return new ErrorCapture; }
  void Execute(vtkObject*, unsigned long, void* callData) override
  {
    if (message.empty() && callData)
    {
      // VTK's text is "ERROR: In file, line N\nvtkClass (0x...): reason"; keep the reason.
      std::string text = static_cast<const char*>(callData);
      const std::size_t colon = text.find("): ");
      text = colon == std::string::npos ? text : text.substr(colon + 3);
      text.erase(std::remove(text.begin(), text.end(), '\n'), text.end());
      message = text;
    }
  }
  std::string message;
};

/// Keeps VTK's pipeline messages (e.g. the executive's "returned failure for request") off the
/// terminal while a reader or writer runs; the reason reaches the user through ErrorCapture.
class QuietOutputWindow : public vtkOutputWindow
{
public:
  static QuietOutputWindow* New() { return new QuietOutputWindow; }
  void DisplayText(const char*) override {}
};

class ScopedQuietVtk
{
public:
  ScopedQuietVtk()
    : previous_(vtkOutputWindow::GetInstance())
  {
    vtkOutputWindow::SetInstance(quiet_);
  }
  ~ScopedQuietVtk() { vtkOutputWindow::SetInstance(previous_); }

private:
  vtkSmartPointer<vtkOutputWindow> previous_;
  vtkNew<QuietOutputWindow> quiet_;
};

void watch(vtkObject* object, ErrorCapture* capture)
{
  object->AddObserver(vtkCommand::ErrorEvent, capture);
  object->AddObserver(vtkCommand::WarningEvent, capture);
}

std::string lowerExtension(const std::string& path)
{
  std::string name = std::filesystem::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (name.size() > 7 && name.substr(name.size() - 7) == ".nii.gz")
  {
    return ".nii.gz";
  }
  const std::size_t dot = name.rfind('.');
  return dot == std::string::npos ? std::string() : name.substr(dot);
}

vtkSmartPointer<vtkAlgorithm> readerFor(const std::string& path, const std::optional<RawLayout>& raw)
{
  const std::string extension = lowerExtension(path);
  if (raw)
  {
    const RawLayout& r = *raw;
    for (int a = 0; a < 3; ++a)
    {
      if (r.dimensions[a] < 1)
      {
        throw InvalidInput("raw dimensions must be positive, got " + std::to_string(r.dimensions[a]));
      }
    }
    const std::uintmax_t expected = std::uintmax_t(r.headerBytes) +
      std::uintmax_t(r.dimensions[0]) * r.dimensions[1] * r.dimensions[2] * scalarTypeSize(r.type);
    const std::uintmax_t actual = std::filesystem::file_size(path);
    if (actual < expected)
    {
      throw InvalidInput("raw file " + path + " has " + std::to_string(actual) + " bytes but --dims/--type need " +
        std::to_string(expected));
    }
    auto reader = vtkSmartPointer<vtkImageReader2>::New();
    reader->SetFileName(path.c_str());
    reader->SetFileDimensionality(3);
    reader->SetDataExtent(0, r.dimensions[0] - 1, 0, r.dimensions[1] - 1, 0, r.dimensions[2] - 1);
    reader->SetDataScalarType(isokd::vtk::vtkTypeOf(r.type));
    reader->SetNumberOfScalarComponents(1);
    reader->SetDataSpacing(r.spacing.x, r.spacing.y, r.spacing.z);
    reader->SetDataOrigin(r.origin.x, r.origin.y, r.origin.z);
    reader->SetHeaderSize(static_cast<unsigned long>(r.headerBytes));
    reader->FileLowerLeftOn(); // rows are stored bottom first, as VTK and Core index them
    if (r.bigEndian)
    {
      reader->SetDataByteOrderToBigEndian();
    }
    else
    {
      reader->SetDataByteOrderToLittleEndian();
    }
    return reader;
  }
  if (extension == ".vti")
  {
    return vtkSmartPointer<vtkXMLImageDataReader>::New();
  }
  if (extension == ".mha" || extension == ".mhd")
  {
    return vtkSmartPointer<vtkMetaImageReader>::New();
  }
  if (extension == ".nrrd" || extension == ".nhdr")
  {
    return vtkSmartPointer<vtkNrrdReader>::New();
  }
  if (extension == ".nii" || extension == ".nii.gz")
  {
    return vtkSmartPointer<vtkNIFTIImageReader>::New();
  }
  throw InvalidInput("unknown volume format '" + extension + "' of " + path +
    " (expected .vti, .mha, .mhd, .nrrd, .nhdr, .nii, .nii.gz, or raw with --dims and --type)");
}

void setFileName(vtkAlgorithm* reader, const std::string& path)
{
  if (auto* xml = vtkXMLImageDataReader::SafeDownCast(reader))
  {
    xml->SetFileName(path.c_str());
  }
  else if (auto* image = vtkImageReader2::SafeDownCast(reader))
  {
    image->SetFileName(path.c_str());
  }
}

/// The point array named by `selection` (else the active scalars, else the first point array).
vtkDataArray* selectArray(vtkImageData* image, const ArraySelection& selection, const std::string& path)
{
  vtkPointData* points = image->GetPointData();
  vtkDataArray* array = nullptr;
  if (!selection.name.empty())
  {
    array = points->GetArray(selection.name.c_str());
    if (!array)
    {
      std::string names;
      for (int n = 0; n < points->GetNumberOfArrays(); ++n)
      {
        names += std::string(n ? ", " : "") + (points->GetArrayName(n) ? points->GetArrayName(n) : "(unnamed)");
      }
      throw InvalidInput(path + " has no point array '" + selection.name +
        "' (it has: " + (names.empty() ? std::string("none") : names) + ")");
    }
  }
  else
  {
    array = isokd::vtk::defaultPointScalars(image);
  }
  if (!array)
  {
    throw InvalidInput(path + " has no point scalars");
  }
  return array;
}
} // namespace

LoadedVolume readVolume(const std::string& path, const std::optional<RawLayout>& raw, const ArraySelection& array)
{
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
  {
    throw InvalidInput("cannot read " + path + ": no such file");
  }
  vtkSmartPointer<vtkAlgorithm> reader = readerFor(path, raw);
  setFileName(reader, path);
  ScopedQuietVtk quiet;
  vtkNew<ErrorCapture> capture;
  watch(reader, capture);
  if (auto* image = vtkImageReader2::SafeDownCast(reader); image && !raw && !image->CanReadFile(path.c_str()))
  {
    throw InvalidInput("cannot read " + path + ": not a valid " + lowerExtension(path) + " file");
  }
  if (!raw && lowerExtension(path) == ".vti")
  {
    refuseTruncatedAppendedData(path);
  }
  reader->UpdateInformation();
  if (capture->message.empty())
  {
    refuseUnreadableExtent(reader, path);
  }
  reader->Update();
  LoadedVolume volume;
  volume.image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  if (!capture->message.empty() || reader->GetErrorCode() != 0 || !volume.image ||
    volume.image->GetNumberOfPoints() == 0)
  {
    throw InvalidInput("cannot read " + path + ": " +
      (capture->message.empty() ? std::string("the file holds no image data") : capture->message));
  }
  // The chosen component, type and geometry as Core sees them: the same code as the VTK filter.
  vtkDataArray* chosen = selectArray(volume.image, array, path);
  isokd::vtk::ScalarView scalars = isokd::vtk::viewScalars(volume.image, chosen, array.component);
  volume.scalars = scalars.component ? scalars.component.Get() : chosen;
  volume.arrayName = chosen->GetName() ? chosen->GetName() : "";
  volume.view = scalars.view;
  volume.orientation = isokd::vtk::orientation(volume.image);
  return volume;
}

void writeImageData(const std::string& path, const VolumeView& view, const std::string& arrayName)
{
  view.validate();
  vtkNew<vtkImageData> image;
  image->SetDimensions(view.dimensions[0], view.dimensions[1], view.dimensions[2]);
  image->SetSpacing(view.spacing.x, view.spacing.y, view.spacing.z);
  image->SetOrigin(view.origin.x, view.origin.y, view.origin.z);
  auto array = vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(isokd::vtk::vtkTypeOf(view.type)));
  array->SetName(arrayName.c_str());
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(view.pointCount());
  std::memcpy(array->GetVoidPointer(0), view.scalars, view.byteSize());
  image->GetPointData()->SetScalars(array);
  vtkNew<vtkXMLImageDataWriter> writer;
  vtkNew<ErrorCapture> capture;
  watch(writer, capture);
  writer->SetInputData(image);
  writer->WriteToOutputStringOn();
  writer->SetDataModeToBinary();
  if (!writer->Write() || !capture->message.empty())
  {
    throw InvalidInput("cannot write " + path + ": " + capture->message);
  }
  writeFileAtomically(path, writer->GetOutputString());
}

void writePng(const std::string& path, const RenderedImage& rendered, bool keepAlpha)
{
  const int components = keepAlpha ? 4 : 3;
  vtkNew<vtkUnsignedCharArray> pixels;
  pixels->SetNumberOfComponents(components);
  pixels->SetNumberOfTuples(vtkIdType(rendered.width) * rendered.height);
  unsigned char* out = pixels->GetPointer(0);
  for (std::size_t p = 0; p < std::size_t(rendered.width) * rendered.height; ++p)
  {
    for (int c = 0; c < components; ++c)
    {
      out[components * p + c] = rendered.rgba[4 * p + c];
    }
  }
  vtkNew<vtkImageData> image;
  image->SetDimensions(rendered.width, rendered.height, 1);
  image->GetPointData()->SetScalars(pixels);
  vtkNew<vtkPNGWriter> writer;
  vtkNew<ErrorCapture> capture;
  watch(writer, capture);
  writer->SetInputData(image);
  writer->WriteToMemoryOn();
  writer->Write();
  vtkUnsignedCharArray* encoded = writer->GetResult();
  if (writer->GetErrorCode() != 0 || !capture->message.empty() || !encoded)
  {
    throw InvalidInput("cannot write " + path + ": " +
      (capture->message.empty() ? std::string("the PNG writer failed") : capture->message));
  }
  writeFileAtomically(path,
    std::string_view(reinterpret_cast<const char*>(encoded->GetPointer(0)), std::size_t(encoded->GetNumberOfValues())));
}

} // namespace isokd::io
