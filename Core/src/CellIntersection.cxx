// Names of the intersection methods, for the command line and reports.
#include "isokd/CellIntersection.h"

#include "isokd/Volume.h"

#include <string>

namespace isokd
{

const char* intersectionMethodName(IntersectionMethod method)
{
  switch (method)
  {
    case IntersectionMethod::Midpoint:
      return "midpoint";
    case IntersectionMethod::Linear:
      return "linear";
    case IntersectionMethod::Neubauer:
      return "neubauer";
    case IntersectionMethod::Exact:
      return "exact";
  }
  return "unknown";
}

IntersectionMethod parseIntersectionMethod(const char* name)
{
  for (IntersectionMethod m : { IntersectionMethod::Midpoint, IntersectionMethod::Linear, IntersectionMethod::Neubauer,
         IntersectionMethod::Exact })
  {
    if (std::string(name) == intersectionMethodName(m))
    {
      return m;
    }
  }
  throw InvalidInput(
    std::string("unknown intersection method '") + name + "' (expected exact, neubauer, linear or midpoint)");
}

} // namespace isokd
