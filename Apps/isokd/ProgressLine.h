// A one-line progress display ("building kD-tree  42%") for long steps, shown only when
// stdout is a terminal, so pipes, logs and scripts see clean output.
#pragma once

#include <functional>
#include <string>

namespace isokd::cli
{

class ProgressLine
{
public:
  explicit ProgressLine(std::string label);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// A callback for Core's progress hooks (fraction 0..1); empty when output is not a terminal.
  std::function<void(double)> callback();
  /// Clears the line.
  void finish();

private:
  std::string label_;
  bool enabled_;
  int shown_ = -1;
};

} // namespace isokd::cli
