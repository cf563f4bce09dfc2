#include "common/io/map_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <thread>

namespace mrslam {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class MapFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mrslam_map_file_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static LineMap MakeMap(size_t n, uint64_t version, uint64_t seed = 1) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> rho(0.0, 30.0), theta(-3.1, 3.1), xy(-20.0, 20.0);
    LineMap map;
    map.stamp = Time::FromNanoseconds(1234567890123);
    map.version = version;
    map.frame_id = "map";
    for (size_t i = 0; i < n; ++i) {
      MapLandmark l;
      l.id = 10 + i;
      l.line = Line2D{rho(rng), theta(rng)};
      l.covariance << 0.01, 0.001, 0.001, 0.002;
      l.first_point = {xy(rng), xy(rng)};
      l.last_point = {xy(rng), xy(rng)};
      l.hits = static_cast<uint32_t>(i);
      l.misses = 3;
      l.existence = 0.75;
      map.landmarks.push_back(l);
    }
    return map;
  }

  static void ExpectSameMap(const LineMap& a, const LineMap& b) {
    EXPECT_EQ(a.stamp, b.stamp);
    EXPECT_EQ(a.version, b.version);
    EXPECT_EQ(a.frame_id, b.frame_id);
    ASSERT_EQ(a.landmarks.size(), b.landmarks.size());
    for (size_t i = 0; i < a.landmarks.size(); ++i) {
      const MapLandmark& x = a.landmarks[i];
      const MapLandmark& y = b.landmarks[i];
      EXPECT_EQ(x.id, y.id);
      // Binary Protobuf doubles round trip exactly.
      EXPECT_EQ(x.line.rho, y.line.rho);
      EXPECT_EQ(x.line.theta, y.line.theta);
      EXPECT_EQ(x.covariance, y.covariance);
      EXPECT_EQ(x.first_point, y.first_point);
      EXPECT_EQ(x.last_point, y.last_point);
      EXPECT_EQ(x.hits, y.hits);
      EXPECT_EQ(x.misses, y.misses);
      EXPECT_EQ(x.existence, y.existence);
    }
  }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  static std::string DecodeError(const std::string& bytes) {
    LineMap map;
    Status status = DecodeLineMapFile(bytes, &map);
    EXPECT_FALSE(status.ok());
    return status.message();
  }

  // Number of entries in the test folder other than `keep`.
  size_t OtherFiles(const std::string& keep) const {
    size_t n = 0;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      if (entry.path().filename() != keep) ++n;
    }
    return n;
  }

  fs::path dir_;
};

TEST_F(MapFileTest, SaveThenLoadGivesTheSameMap) {
  const LineMap map = MakeMap(50, 7);
  ASSERT_TRUE(SaveLineMapFile(map, Path("a.map")).ok());
  LineMap loaded;
  Status status = LoadLineMapFile(Path("a.map"), &loaded);
  ASSERT_TRUE(status.ok()) << status.message();
  ExpectSameMap(map, loaded);
  EXPECT_EQ(OtherFiles("a.map"), 0u) << "the temporary file must be gone";
}

TEST_F(MapFileTest, EmptyMapRoundTrips) {
  LineMap map;
  map.frame_id = "world";
  LineMap loaded = MakeMap(3, 1);
  ASSERT_TRUE(DecodeLineMapFile(EncodeLineMapFile(map), &loaded).ok());
  ExpectSameMap(map, loaded);
}

TEST_F(MapFileTest, SavingOverAnExistingMapReplacesIt) {
  ASSERT_TRUE(SaveLineMapFile(MakeMap(5, 1), Path("a.map")).ok());
  const LineMap second = MakeMap(8, 2, 99);
  ASSERT_TRUE(SaveLineMapFile(second, Path("a.map")).ok());
  LineMap loaded;
  ASSERT_TRUE(LoadLineMapFile(Path("a.map"), &loaded).ok());
  ExpectSameMap(second, loaded);
}

TEST_F(MapFileTest, RejectsBadMagic) {
  std::string bytes = EncodeLineMapFile(MakeMap(2, 1));
  bytes[0] = 'X';
  EXPECT_THAT(DecodeError(bytes), HasSubstr("bad magic"));
  EXPECT_THAT(DecodeError("FLASER 361 1 2 3"), HasSubstr("bad magic"));
}

TEST_F(MapFileTest, RejectsWrongVersion) {
  std::string bytes = EncodeLineMapFile(MakeMap(2, 1));
  bytes[8] = static_cast<char>(kLineMapSchemaVersion + 1);
  EXPECT_THAT(DecodeError(bytes), HasSubstr("wrong version"));
}

TEST_F(MapFileTest, RejectsTruncatedFileAtEveryLength) {
  const std::string bytes = EncodeLineMapFile(MakeMap(4, 1));
  for (size_t n = kLineMapFileMagic.size(); n < bytes.size(); ++n) {
    EXPECT_THAT(DecodeError(bytes.substr(0, n)), HasSubstr("truncated")) << "length " << n;
  }
}

TEST_F(MapFileTest, RejectsAFlippedPayloadBitByCrc) {
  std::string bytes = EncodeLineMapFile(MakeMap(4, 1));
  bytes[kLineMapFileHeaderSize + 10] ^= 0x04;
  EXPECT_THAT(DecodeError(bytes), HasSubstr("CRC"));
}

TEST_F(MapFileTest, RejectsNaNAndNamesTheLandmark) {
  LineMap map = MakeMap(4, 1);
  map.landmarks[2].line.rho = std::numeric_limits<double>::quiet_NaN();
  // Encode bypasses validation, as a foreign writer would.
  const std::string message = DecodeError(EncodeLineMapFile(map));
  EXPECT_THAT(message, HasSubstr("landmark 2 (id 12)"));
  EXPECT_THAT(message, HasSubstr("not finite"));
}

TEST_F(MapFileTest, RejectsANonPositiveSemiDefiniteCovariance) {
  LineMap map = MakeMap(4, 1);
  map.landmarks[1].covariance << 0.01, 0.5, 0.5, 0.01;  // determinant < 0
  EXPECT_THAT(DecodeError(EncodeLineMapFile(map)), HasSubstr("positive semi-definite"));
  map.landmarks[1].covariance << 0.01, 0.001, 0.002, 0.01;
  EXPECT_THAT(DecodeError(EncodeLineMapFile(map)), HasSubstr("not symmetric"));
}

TEST_F(MapFileTest, RejectsDuplicateIds) {
  LineMap map = MakeMap(4, 1);
  map.landmarks[3].id = map.landmarks[0].id;
  const std::string message = DecodeError(EncodeLineMapFile(map));
  EXPECT_THAT(message, HasSubstr("duplicate id"));
  EXPECT_THAT(message, HasSubstr("landmark 0"));
}

TEST_F(MapFileTest, RejectsANonCanonicalLineAndExistenceOutOfRange) {
  LineMap map = MakeMap(2, 1);
  map.landmarks[0].line.rho = -1.0;
  EXPECT_THAT(DecodeError(EncodeLineMapFile(map)), HasSubstr("not canonical"));
  map = MakeMap(2, 1);
  map.landmarks[1].existence = 1.5;
  EXPECT_THAT(DecodeError(EncodeLineMapFile(map)), HasSubstr("existence"));
}

TEST_F(MapFileTest, SaveRefusesAnInvalidMapAndKeepsTheOldOne) {
  const LineMap old_map = MakeMap(3, 1);
  ASSERT_TRUE(SaveLineMapFile(old_map, Path("a.map")).ok());
  LineMap bad = MakeMap(3, 2);
  bad.landmarks[0].covariance(0, 0) = -1.0;
  EXPECT_FALSE(SaveLineMapFile(bad, Path("a.map")).ok());
  LineMap loaded;
  ASSERT_TRUE(LoadLineMapFile(Path("a.map"), &loaded).ok());
  ExpectSameMap(old_map, loaded);
}

TEST_F(MapFileTest, LoadNamesTheFileAndAMissingFile) {
  LineMap map;
  Status status = LoadLineMapFile(Path("missing.map"), &map);
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr("missing.map"));
  std::ofstream(Path("text.map")) << "not a map";
  status = LoadLineMapFile(Path("text.map"), &map);
  EXPECT_THAT(status.message(), HasSubstr("text.map: not a line map file"));
}

TEST_F(MapFileTest, FailureBetweenWriteAndRenameLeavesTheOldMap) {
  const LineMap old_map = MakeMap(5, 1);
  ASSERT_TRUE(SaveLineMapFile(old_map, Path("a.map")).ok());
  MapSaveHooks hooks;
  hooks.before_rename = [] { return Status::Error("injected failure"); };
  Status status = SaveLineMapFile(MakeMap(500, 2), Path("a.map"), hooks);
  EXPECT_THAT(status.message(), HasSubstr("injected failure"));
  LineMap loaded;
  ASSERT_TRUE(LoadLineMapFile(Path("a.map"), &loaded).ok());
  ExpectSameMap(old_map, loaded);
  EXPECT_EQ(OtherFiles("a.map"), 0u) << "the temporary file must be removed";
}

TEST_F(MapFileTest, ProcessKilledBeforeRenameLeavesTheOldMapLoadable) {
  const LineMap old_map = MakeMap(5, 1);
  ASSERT_TRUE(SaveLineMapFile(old_map, Path("a.map")).ok());
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    MapSaveHooks hooks;
    hooks.before_rename = [] {
      ::raise(SIGKILL);  // dies with the new map fully written, but not yet renamed
      return Status::Ok();
    };
    SaveLineMapFile(MakeMap(1000, 2), Path("a.map"), hooks);
    ::_exit(0);
  }
  int wstatus = 0;
  ASSERT_EQ(::waitpid(child, &wstatus, 0), child);
  ASSERT_TRUE(WIFSIGNALED(wstatus) && WTERMSIG(wstatus) == SIGKILL);
  LineMap loaded;
  Status status = LoadLineMapFile(Path("a.map"), &loaded);
  ASSERT_TRUE(status.ok()) << status.message();
  ExpectSameMap(old_map, loaded);
}

TEST_F(MapFileTest, ProcessKilledAtAnyMomentOfRepeatedSavesLeavesAWholeMap) {
  // A child saves a large map over and over; it is killed at several moments while the
  // temporary files come and go. Whatever the moment, the file is one whole map: the old
  // one or one of the new ones, never a mix or a torn one.
  const LineMap old_map = MakeMap(5, 1);
  const LineMap new_map = MakeMap(200000, 2);  // ~15 MB: writing it takes a while
  for (int delay_ms : {0, 1, 3, 10, 30}) {
    ASSERT_TRUE(SaveLineMapFile(old_map, Path("a.map")).ok());
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (;;) SaveLineMapFile(new_map, Path("a.map"));
    }
    // Wait until the child is writing a temporary file, so the kill lands mid-save.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (OtherFiles("a.map") == 0 && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    EXPECT_GT(OtherFiles("a.map"), 0u) << "the child never started writing";
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ::kill(child, SIGKILL);
    int wstatus = 0;
    ASSERT_EQ(::waitpid(child, &wstatus, 0), child);
    LineMap loaded;
    Status status = LoadLineMapFile(Path("a.map"), &loaded);
    ASSERT_TRUE(status.ok()) << "killed after " << delay_ms << " ms: " << status.message();
    ExpectSameMap(loaded.version == 1 ? old_map : new_map, loaded);
    for (const auto& entry : fs::directory_iterator(dir_)) {
      if (entry.path().filename() != "a.map") fs::remove(entry.path());  // crash leftovers
    }
  }
}

}  // namespace
}  // namespace mrslam
