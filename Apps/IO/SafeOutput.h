// Writing the tool's output files without ever losing a file: an output that is one of the
// inputs is refused, and every file is written to a temporary file in the same folder and
// renamed over the target only once all of it is on disk, so an interrupted run, a full disk
// or a failing writer leaves the previous file as it was.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace isokd::io
{

/// Throws InvalidInput when `output` names the same file as one of `inputs` (same device and
/// inode, whatever the spelling: links, "..", other relative paths). Inputs that do not exist
/// are ignored.
void refuseOutputThatIsAnInput(const std::string& output, const std::vector<std::string>& inputs);

/// Replaces `path` by `bytes` atomically (temporary file, checked writes, fsync, rename). The
/// file gets the mode of the file it replaces, else 0666 less the umask. On failure the
/// temporary file is removed, `path` is untouched and InvalidInput names the reason; SIGINT or
/// SIGTERM during the write remove the temporary file too.
void writeFileAtomically(const std::string& path, std::string_view bytes);

} // namespace isokd::io
