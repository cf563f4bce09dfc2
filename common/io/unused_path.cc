#include "common/io/unused_path.h"

#include <filesystem>

namespace mrslam {

std::string UnusedPath(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::exists(path, error)) return path;
  const fs::path p(path);
  const fs::path base = p.parent_path() / p.stem();
  for (int n = 1;; ++n) {
    fs::path candidate = base;
    candidate += "." + std::to_string(n) + p.extension().string();
    if (!fs::exists(candidate, error)) return candidate.string();
  }
}

}  // namespace mrslam
