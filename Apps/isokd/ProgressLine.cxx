// Terminal progress line: carriage return + percentage, cleared when the step is done.
#include "ProgressLine.h"

#include <cstdio>
#include <unistd.h>

namespace isokd::cli
{

ProgressLine::ProgressLine(std::string label)
  : label_(std::move(label))
  , enabled_(isatty(STDOUT_FILENO) == 1)
{
}

ProgressLine::~ProgressLine()
{
  finish();
}

std::function<void(double)> ProgressLine::callback()
{
  if (!enabled_)
  {
    return {};
  }
  return [this](double fraction)
  {
    const int percent = int(fraction * 100.0);
    if (percent != shown_)
    {
      shown_ = percent;
      std::printf("\r%s %3d%%", label_.c_str(), percent);
      std::fflush(stdout);
    }
  };
}

void ProgressLine::finish()
{
  if (enabled_ && shown_ >= 0)
  {
    std::printf("\r%*s\r", int(label_.size()) + 6, "");
    std::fflush(stdout);
  }
  shown_ = -1;
}

} // namespace isokd::cli
