// The one error type of Core, caught at the boundaries (the CLI's one-line message, the VTK
// classes' vtkErrorMacro).
#pragma once

#include <stdexcept>

namespace isokd
{

/// Errors from bad input (volume, camera, image size, parameters); `what()` is one readable line.
class InvalidInput : public std::invalid_argument
{
public:
  using std::invalid_argument::invalid_argument;
};

} // namespace isokd
