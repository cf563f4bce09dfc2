#include "common/dds/reactor.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "common/dds/conversions.h"
#include "tests/support/test_domains.h"

namespace mrslam::dds {
namespace {

class ReactorTest : public ::testing::Test {
 protected:
  ReactorTest()
      : participant_(mrslam::testing::kReactorTestDomain, mrslam::testing::LoopbackConfig()),
        // ctest runs each of these tests as its own process, two at a time, on the one
        // domain: the process id in the prefix keeps one test's reader from another's
        // writer (it matched, and MatchedReaders said 2).
        topic_(participant_, topics::kGyro, "reactor_test/" + std::to_string(::getpid()) + "/"),
        writer_(participant_, topic_),
        reader_(participant_, topic_, "chair1"),
        reactor_(participant_) {}

  void WriteGyro(const std::string& robot, uint64_t seq) {
    YawRateSample s;
    s.seq = seq;
    s.stamp = Time::FromNanoseconds(static_cast<int64_t>(seq) * 1000);
    s.yaw_rate = 0.5;
    mrslam_YawRate msg;
    ToIdl(s, robot, &msg);
    ASSERT_TRUE(writer_.Write(msg).ok());
  }

  Participant participant_;
  Topic<mrslam_YawRate> topic_;
  Writer<mrslam_YawRate> writer_;
  Reader<mrslam_YawRate> reader_;
  Reactor reactor_;
};

TEST_F(ReactorTest, DispatchesDataOfItsRobotOnlyAndMatches) {
  std::vector<uint64_t> seqs;
  uint32_t matched = 0;
  reactor_.OnData(
      reader_, [&](const mrslam_YawRate& m, const dds_sample_info_t&) { seqs.push_back(m.seq); });
  reactor_.OnPublicationMatched(writer_.handle(), [&](const dds_publication_matched_status_t& s) {
    matched = s.current_count;
  });
  for (int i = 0; i < 50 && matched == 0; ++i) reactor_.WaitAndDispatch(Duration::Milliseconds(20));
  EXPECT_EQ(matched, 1u);
  WriteGyro("chair1", 1);
  WriteGyro("chair2", 2);  // another wheelchair on the same domain
  WriteGyro("chair1", 3);
  for (int i = 0; i < 50 && seqs.size() < 2; ++i)
    reactor_.WaitAndDispatch(Duration::Milliseconds(20));
  EXPECT_EQ(seqs, (std::vector<uint64_t>{1, 3}));
  EXPECT_EQ(reader_.other_robot_samples(), 1u);
}

TEST_F(ReactorTest, AWriterCountsTheReadersOfItsRobotAndOfAnyRobotButNotOfAnother) {
  Reader<mrslam_YawRate> other_robot(participant_, topic_, "chair2");
  Reader<mrslam_YawRate> any_robot(participant_, topic_);  // a viewer of every robot
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (writer_.MatchedReaders() < 3 && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(writer_.MatchedReaders(), 3u);
  EXPECT_EQ(MatchedReadersOfRobot(writer_.handle(), "chair1"), 2u);  // its own + any
  EXPECT_EQ(MatchedReadersOfRobot(writer_.handle(), "chair2"), 2u);
  EXPECT_EQ(MatchedReadersOfRobot(writer_.handle(), "chair3"), 1u);  // any robot's only
  EXPECT_EQ(MatchedReadersOfRobot(writer_.handle(), "chair"), 1u);   // the whole id
}

TEST_F(ReactorTest, StopFromAnotherThreadEndsRun) {
  int idle_calls = 0;
  std::thread stopper([this] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    reactor_.Stop();
  });
  const auto start = std::chrono::steady_clock::now();
  reactor_.Run(Duration::Milliseconds(10), [&] { ++idle_calls; });
  stopper.join();
  EXPECT_TRUE(reactor_.stopped());
  EXPECT_GT(idle_calls, 0) << "periodic work must run while no sample arrives";
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_EQ(reactor_.WaitAndDispatch(Duration::Milliseconds(10)), 0);
}

TEST_F(ReactorTest, TakePendingDeliversWhatArrivedBeforeAStop) {
  std::vector<uint64_t> seqs;
  reactor_.OnData(
      reader_, [&](const mrslam_YawRate& m, const dds_sample_info_t&) { seqs.push_back(m.seq); });
  for (int i = 0; i < 100 && writer_.MatchedReaders() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(writer_.MatchedReaders(), 1u);
  WriteGyro("chair1", 7);
  WriteGyro("chair1", 8);
  reactor_.Stop();
  EXPECT_EQ(reactor_.WaitAndDispatch(Duration::Milliseconds(10)), 0);  // stopped: no wait
  // Delivery is asynchronous, even on loopback in one process: poll until both are in.
  for (int i = 0; i < 100 && seqs.size() < 2; ++i) {
    reactor_.TakePending();
    if (seqs.size() < 2) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(seqs, (std::vector<uint64_t>{7, 8}));
  reactor_.TakePending();  // nothing left: delivers nothing twice
  EXPECT_EQ(seqs.size(), 2u);
}

TEST(DdsErrorTest, MessageCarriesTheDdsReturnCodeText) {
  // An invalid domain id: creating a participant fails with a DDS error, not a crash.
  try {
    Participant p(DDS_DOMAIN_DEFAULT - 1, mrslam::testing::LoopbackConfig());
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("creating"), std::string::npos) << e.what();
    EXPECT_LT(e.code(), 0);
  }
}

}  // namespace
}  // namespace mrslam::dds
