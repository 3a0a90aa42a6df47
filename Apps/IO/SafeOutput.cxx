// Output files that never replace an input and never leave a partial file in place.
#include "SafeOutput.h"

#include "isokd/Volume.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sys/stat.h>
#include <unistd.h>

namespace isokd::io
{

void refuseOutputThatIsAnInput(const std::string& output, const std::vector<std::string>& inputs)
{
  std::error_code error;
  for (const std::string& input : inputs)
  {
    if (!input.empty() && std::filesystem::equivalent(output, input, error) && !error)
    {
      throw InvalidInput("the output " + output + " is the input file " + input + "; choose another output path");
    }
  }
}

namespace
{
/// The temporary file being written, for the signal handler (a fixed buffer: the handler may
/// only call async-signal-safe functions).
char pendingTemporary[4096];

extern "C" void removePendingAndReraise(int signal)
{
  if (pendingTemporary[0] != '\0')
  {
    ::unlink(pendingTemporary);
  }
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

/// Installs the handler for SIGINT and SIGTERM while alive; restores the previous ones.
class PendingTemporary
{
public:
  explicit PendingTemporary(const std::string& path)
  {
    std::strncpy(pendingTemporary, path.c_str(), sizeof(pendingTemporary) - 1);
    previousInt_ = std::signal(SIGINT, removePendingAndReraise);
    previousTerm_ = std::signal(SIGTERM, removePendingAndReraise);
  }
  ~PendingTemporary()
  {
    std::signal(SIGINT, previousInt_);
    std::signal(SIGTERM, previousTerm_);
    pendingTemporary[0] = '\0';
  }
  PendingTemporary(const PendingTemporary&) = delete;
  PendingTemporary& operator=(const PendingTemporary&) = delete;

private:
  void (*previousInt_)(int) = SIG_DFL;
  void (*previousTerm_)(int) = SIG_DFL;
};

mode_t modeFor(const std::string& path)
{
  struct stat existing;
  if (::stat(path.c_str(), &existing) == 0)
  {
    return existing.st_mode & 07777;
  }
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}
} // namespace

void writeFileAtomically(const std::string& path, std::string_view bytes)
{
  const std::filesystem::path target(path);
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::string temporary = (folder / ("." + target.filename().string() + ".isokd-XXXXXX")).string();
  if (temporary.size() >= sizeof(pendingTemporary))
  {
    throw InvalidInput("cannot write " + path + ": the path is too long");
  }
  auto fail = [&](const char* step, int code)
  {
    ::unlink(temporary.c_str());
    throw InvalidInput("cannot write " + path + ": " + step + ": " + std::strerror(code));
  };
  const int fd = ::mkstemp(temporary.data());
  if (fd < 0)
  {
    throw InvalidInput("cannot write " + path + ": " + std::strerror(errno));
  }
  PendingTemporary pending(temporary);
  std::size_t written = 0;
  while (written < bytes.size())
  {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR)
    {
      continue;
    }
    if (n <= 0)
    {
      const int code = n < 0 ? errno : ENOSPC;
      ::close(fd);
      fail("writing", code);
    }
    written += std::size_t(n);
  }
  if (::fchmod(fd, modeFor(path)) != 0 || ::fsync(fd) != 0)
  {
    const int code = errno;
    ::close(fd);
    fail("flushing", code);
  }
  if (::close(fd) != 0)
  {
    fail("closing", errno);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0)
  {
    fail("renaming into place", errno);
  }
}

} // namespace isokd::io
