// Declared extents and appended-data sizes against the machine's memory and the file's size.
#include "DeclaredSize.h"

#include "isokd/Volume.h"

#include <vtkAlgorithm.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <unistd.h>
#include <vector>

namespace isokd::io
{

namespace
{
double physicalMemoryBytes()
{
  const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && pageSize > 0 ? double(pages) * double(pageSize) : 1e18;
}

/// Bytes per point of the point arrays the reader announced (1 when it announced none).
double bytesPerPoint(vtkInformation* output)
{
  double bytes = 0.0;
  vtkInformationVector* arrays = output->Get(vtkDataObject::POINT_DATA_VECTOR());
  for (int n = 0; arrays && n < arrays->GetNumberOfInformationObjects(); ++n)
  {
    vtkInformation* array = arrays->GetInformationObject(n);
    const int components = array->Has(vtkDataObject::FIELD_NUMBER_OF_COMPONENTS())
      ? array->Get(vtkDataObject::FIELD_NUMBER_OF_COMPONENTS())
      : 1;
    const int type = array->Has(vtkDataObject::FIELD_ARRAY_TYPE()) ? array->Get(vtkDataObject::FIELD_ARRAY_TYPE()) : 0;
    const int size = type ? vtkDataArray::GetDataTypeSize(type) : 1;
    bytes += double(std::max(1, components)) * std::max(1, size);
  }
  return std::max(1.0, bytes);
}
} // namespace

void refuseUnreadableExtent(vtkAlgorithm* reader, const std::string& path)
{
  vtkInformation* output = reader->GetOutputInformation(0);
  if (!output || !output->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    return; // the reader reports its own error on Update()
  }
  int extent[6];
  output->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  double points = 1.0;
  std::string size;
  for (int a = 0; a < 3; ++a)
  {
    const double n = double(extent[2 * a + 1]) - double(extent[2 * a]) + 1.0;
    if (!(n >= 1.0))
    {
      throw InvalidInput("cannot read " + path + ": its whole extent is empty");
    }
    points *= n;
    size += (a ? "x" : "") + std::to_string(std::int64_t(n));
  }
  const double bytes = points * bytesPerPoint(output), memory = physicalMemoryBytes();
  if (bytes > memory)
  {
    char text[128];
    std::snprintf(text, sizeof(text), "%.3g bytes of point data, more than this machine's %.3g", bytes, memory);
    throw InvalidInput("cannot read " + path + ": it declares " + size + " points (" + text + ")");
  }
}

std::uintmax_t appendedDataEnd(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  // The XML header up to the appended data (all of a file without any).
  std::string header;
  std::size_t start = std::string::npos;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof(chunk)) || in.gcount() > 0)
  {
    const std::size_t searchFrom = header.size() > 16 ? header.size() - 16 : 0;
    header.append(chunk, std::size_t(in.gcount()));
    const std::size_t tag = header.find("<AppendedData", searchFrom);
    if (tag != std::string::npos)
    {
      const std::size_t close = header.find('>', tag), underscore = header.find('_', close);
      if (close == std::string::npos || underscore == std::string::npos)
      {
        continue; // the tag's end or the marker lies in the next chunk
      }
      const std::string appended = header.substr(tag, close - tag);
      if (appended.find("encoding=\"raw\"") == std::string::npos)
      {
        return 0; // base64 appended data: a cut shows as an XML error
      }
      start = underscore + 1;
      header.resize(tag);
      break;
    }
  }
  if (start == std::string::npos)
  {
    return 0;
  }
  const std::size_t headerWord = header.find("header_type=\"UInt64\"") != std::string::npos ? 8 : 4;
  const bool compressed = std::regex_search(header, std::regex("<VTKFile[^>]*compressor=\"[^\"]+\""));
  const std::uintmax_t fileSize = std::filesystem::file_size(path);
  in.clear();
  auto word = [&](std::uintmax_t at) -> std::uintmax_t
  {
    if (at + headerWord > fileSize)
    {
      throw InvalidInput("cannot read " + path + ": the file is truncated (an appended array starts past its end)");
    }
    std::uint64_t value = 0;
    in.seekg(std::streamoff(at));
    in.read(reinterpret_cast<char*>(&value), std::streamsize(headerWord)); // little-endian, as VTK writes here
    return value;
  };
  std::uintmax_t end = 0;
  const std::regex arrayTag("<(DataArray|Array)\\b[^>]*>"), offsetAttribute("offset=\"([0-9]+)\"");
  for (auto it = std::sregex_iterator(header.begin(), header.end(), arrayTag); it != std::sregex_iterator(); ++it)
  {
    const std::string tag = it->str();
    std::smatch offset;
    if (tag.find("format=\"appended\"") == std::string::npos || !std::regex_search(tag, offset, offsetAttribute))
    {
      continue;
    }
    const std::uintmax_t at = start + std::stoull(offset[1]);
    std::uintmax_t arrayEnd = 0;
    if (!compressed)
    {
      arrayEnd = at + headerWord + word(at);
    }
    else
    {
      // Blocks, block size, last block size, then each block's compressed size.
      const std::uintmax_t blocks = word(at);
      if (blocks > fileSize)
      {
        throw InvalidInput("cannot read " + path + ": the file is truncated or corrupt (bad appended block count)");
      }
      arrayEnd = at + headerWord * (3 + blocks);
      for (std::uintmax_t b = 0; b < blocks; ++b)
      {
        arrayEnd += word(at + headerWord * (3 + b));
      }
    }
    end = std::max(end, arrayEnd);
  }
  return end;
}

void refuseTruncatedAppendedData(const std::string& path)
{
  const std::uintmax_t needed = appendedDataEnd(path), size = std::filesystem::file_size(path);
  if (needed > size)
  {
    throw InvalidInput("cannot read " + path + ": the file is truncated (its appended data needs " +
      std::to_string(needed) + " bytes, the file has " + std::to_string(size) + ")");
  }
}

} // namespace isokd::io
