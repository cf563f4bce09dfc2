#include "common/io/unused_path.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace mrslam {
namespace {

TEST(UnusedPathTest, NumbersTheNameRatherThanReuseAnExistingFile) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "unused_path";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string run = (dir / "run.rec").string();
  EXPECT_EQ(UnusedPath(run), run);
  std::ofstream(run) << "x";
  EXPECT_EQ(UnusedPath(run), (dir / "run.1.rec").string());
  std::ofstream(dir / "run.1.rec") << "x";
  EXPECT_EQ(UnusedPath(run), (dir / "run.2.rec").string());
  EXPECT_EQ(UnusedPath((dir / "noext").string()), (dir / "noext").string());
  std::ofstream(dir / "noext") << "x";
  EXPECT_EQ(UnusedPath((dir / "noext").string()), (dir / "noext.1").string());
}

}  // namespace
}  // namespace mrslam
