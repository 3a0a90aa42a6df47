// Checks of what a volume file declares against what can be read, made before VTK's reader
// reads the data: VTK aborts the process on an extent whose points cannot be allocated, and
// fills the missing bytes of a truncated raw-appended .vti with zeros without an error.
#pragma once

#include <cstdint>
#include <string>

class vtkAlgorithm;

namespace isokd::io
{

/// Throws InvalidInput when the whole extent that `reader` declares (after UpdateInformation)
/// is empty or its point arrays need more bytes than this machine's memory.
void refuseUnreadableExtent(vtkAlgorithm* reader, const std::string& path);

/// The bytes a .vti file's raw appended data needs (offset of its last array's end from the
/// start of the file), from the header of every appended array; 0 when the file has no raw
/// appended data. Throws InvalidInput when an array's header lies past the end of the file.
std::uintmax_t appendedDataEnd(const std::string& path);

/// Throws InvalidInput when `path` is a .vti whose raw appended data is cut short.
void refuseTruncatedAppendedData(const std::string& path);

} // namespace isokd::io
