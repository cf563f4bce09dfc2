#ifndef MRSLAM_COMMON_IO_UNUSED_PATH_H_
#define MRSLAM_COMMON_IO_UNUSED_PATH_H_

// A file name that does not exist yet, so that a writer never truncates an earlier output:
// `path` itself if it is free, otherwise the first free of stem.1.ext, stem.2.ext, ...
// (run.rec -> run.1.rec), as a restarted recorder must not destroy what it recorded
// before it was killed.

#include <string>

namespace mrslam {

std::string UnusedPath(const std::string& path);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_IO_UNUSED_PATH_H_
