#include "common/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace mrslam {
namespace {

// Writes all of `bytes` to `fd`, retrying short writes and EINTR.
bool WriteAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    bytes.remove_prefix(static_cast<size_t>(n));
  }
  return true;
}

}  // namespace

std::string ErrnoText(const std::string& what, const std::string& path) {
  return what + " " + path + ": " + std::strerror(errno);
}

Status WriteFileAtomically(const std::string& path, std::string_view bytes,
                           const AtomicWriteHooks& hooks) {
  // The temporary file lives in the target's folder so that rename() is atomic (same file
  // system) and a crash leaves the old file in place.
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  if (base.empty()) return Status::Error("path " + path + " names a folder");
  std::string temp = dir + "/." + base + ".tmp.XXXXXX";
  std::vector<char> temp_chars(temp.begin(), temp.end());
  temp_chars.push_back('\0');
  const int fd = ::mkstemp(temp_chars.data());
  if (fd < 0) return Status::Error(ErrnoText("cannot create a temporary file in", dir));
  temp = temp_chars.data();
  auto fail = [&](const std::string& message) {
    ::unlink(temp.c_str());
    return Status::Error(message);
  };
  // mkstemp makes 0600 files; these are ordinary documents (this mirrors
  // open(..., 0644) under umask 022).
  ::fchmod(fd, 0644);
  if (!WriteAll(fd, bytes)) {
    const std::string message = ErrnoText("cannot write", temp);
    ::close(fd);
    return fail(message);
  }
  if (::fsync(fd) != 0) {
    const std::string message = ErrnoText("cannot fsync", temp);
    ::close(fd);
    return fail(message);
  }
  if (::close(fd) != 0) return fail(ErrnoText("cannot close", temp));
  if (hooks.before_rename) {
    Status hook = hooks.before_rename();
    if (!hook.ok()) return fail("save of " + path + " aborted before rename: " + hook.message());
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    return fail(ErrnoText("cannot rename " + temp + " to", path));
  }
  // The rename is durable only once the folder entry is on disk.
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dir_fd < 0) return Status::Error(ErrnoText("saved, but cannot open the folder", dir));
  const bool synced = ::fsync(dir_fd) == 0;
  const std::string sync_error = synced ? "" : ErrnoText("saved, but cannot fsync the folder", dir);
  ::close(dir_fd);
  if (!synced) return Status::Error(sync_error);
  return Status::Ok();
}

}  // namespace mrslam
