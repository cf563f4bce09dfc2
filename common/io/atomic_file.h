#ifndef MRSLAM_COMMON_IO_ATOMIC_FILE_H_
#define MRSLAM_COMMON_IO_ATOMIC_FILE_H_

// Replacing a file so that it always holds either its old contents or the new ones,
// whatever happens mid-way (a SIGKILL, a power cut): write a temporary file in the same
// folder, fsync it, rename it over the target, fsync the folder. Map files and the
// estimator's checkpoint are saved this way.

#include <functional>
#include <string>
#include <string_view>

#include "common/status/status.h"

namespace mrslam {

// Test seam: called after the temporary file is written and synced, before it is renamed
// over the target. An error aborts the write there (as a crash would).
struct AtomicWriteHooks {
  std::function<Status()> before_rename;
};

// On failure the temporary file is removed (a crash can leave a ".<name>.tmp.*" file
// behind; nothing reads it). The new file is 0644 (before the umask).
Status WriteFileAtomically(const std::string& path, std::string_view bytes,
                           const AtomicWriteHooks& hooks = {});

// "what path: strerror(errno)".
std::string ErrnoText(const std::string& what, const std::string& path);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_IO_ATOMIC_FILE_H_
