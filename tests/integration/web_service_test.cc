// The live view: its state (what is drawn, in which frame, when a service counts as lost)
// and the service over DDS and HTTP, in-process on the test's own domain.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "common/dds/conversions.h"
#include "common/dds/participant.h"
#include "common/dds/qos_profiles.h"
#include "common/dds/typed_entities.h"
#include "services/web/web_server.h"
#include "services/web/web_service.h"
#include "services/web/web_view_state.h"
#include "tests/support/test_domains.h"

// Last: it brings <resolv.h>, whose `_res` macro breaks Eigen's headers after it.
#include <httplib.h>

namespace mrslam {
namespace {

using nlohmann::json;

PoseEstimate PoseAt(double t, double x, double y, double theta) {
  PoseEstimate pose;
  pose.stamp = Time::FromSeconds(t);
  pose.map_from_robot = Pose2D(x, y, theta);
  pose.covariance = Eigen::Vector3d(0.04, 0.01, 0.001).asDiagonal();
  pose.status = EstimatorStatus::kOk;
  return pose;
}

LineMap OneWall(uint64_t version) {
  LineMap map;
  map.version = version;
  MapLandmark wall;
  wall.first_point = {0.0, 2.0};
  wall.last_point = {4.0, 2.0};
  map.landmarks.push_back(wall);
  return map;
}

TEST(WebViewStateTest, PositionEllipseHasTheCovariancesAxesAtNinetyFivePercent) {
  const Ellipse e = PositionEllipse95(Eigen::Vector2d(4.0, 1.0).asDiagonal());
  EXPECT_NEAR(e.major, std::sqrt(5.991 * 4.0), 1e-9);
  EXPECT_NEAR(e.minor, std::sqrt(5.991), 1e-9);
  EXPECT_NEAR(std::abs(std::sin(e.angle)), 0.0, 1e-9);  // along x
  Eigen::Matrix2d tilted;
  tilted << 2.0, 1.0, 1.0, 2.0;  // eigenvalues 3 and 1, major axis along (1, 1)
  const Ellipse t = PositionEllipse95(tilted);
  EXPECT_NEAR(t.major, std::sqrt(5.991 * 3.0), 1e-9);
  EXPECT_NEAR(std::abs(std::cos(t.angle - kPi / 4)), 1.0, 1e-9);
  const Ellipse bad = PositionEllipse95(Eigen::Matrix2d::Constant(NAN));
  EXPECT_EQ(bad.major, 0.0);
}

TEST(WebViewStateTest, EachRobotIsDrawnApartWithItsScanInTheMapFrameAtItsPose) {
  WebViewState state;
  state.OnMap("wheelchair1", OneWall(3));
  state.OnMap("wheelchair1", OneWall(2));  // older: ignored
  state.OnPose("wheelchair1", PoseAt(1.0, 1.0, 2.0, kPi / 2));
  state.OnPose("wheelchair2", PoseAt(1.0, -5.0, 0.0, 0.0));
  LaserScan scan;
  scan.stamp = Time::FromSeconds(1.0);
  scan.angle_min = 0.0;
  scan.angle_increment = 0.01;
  scan.range_min = 0.1;
  scan.range_max = 10.0;
  scan.ranges = {1.0f, NAN, 20.0f};  // one return, a NaN and one beyond the range
  state.OnScan("wheelchair1", scan);
  LineScan lines;
  lines.stamp = Time::FromSeconds(1.0);
  LineFeature line;
  line.first_point = {1.0, -1.0};
  line.last_point = {1.0, 1.0};
  lines.lines.push_back(line);
  state.OnLines("wheelchair1", lines);

  const json view = json::parse(state.ToJson(Time::FromSeconds(10.0)));
  ASSERT_EQ(view["robots"].size(), 2u);
  const json& one = view["robots"]["wheelchair1"];
  EXPECT_EQ(one["map"]["version"], 3);
  EXPECT_EQ(one["map"]["lines"][0], json::array({0.0, 2.0, 4.0, 2.0}));
  // Robot at (1, 2) facing +y: the beam ahead at 1 m ends at (1, 3).
  ASSERT_EQ(one["scan"]["points"].size(), 1u);
  EXPECT_NEAR(one["scan"]["points"][0][0].get<double>(), 1.0, 1e-3);
  EXPECT_NEAR(one["scan"]["points"][0][1].get<double>(), 3.0, 1e-3);
  EXPECT_EQ(one["scan"]["lines"][0], json::array({2.0, 3.0, 0.0, 3.0}));
  EXPECT_EQ(one["pose"]["status"], "ok");
  EXPECT_NEAR(one["pose"]["ellipse"]["major"].get<double>(), std::sqrt(5.991 * 0.04), 1e-3);
  const json& two = view["robots"]["wheelchair2"];
  EXPECT_FALSE(two.contains("map"));
  EXPECT_EQ(two["scan"]["points"].size(), 0u);  // wheelchair1's scan is not wheelchair2's
  EXPECT_EQ(two["pose"]["x"], -5.0);
}

TEST(WebViewStateTest, TheTrajectoryKeepsStepsAndIsThinnedNeverLosingTheNewestPose) {
  WebViewLimits limits;
  limits.max_trajectory_points = 10;
  limits.trajectory_step_m = 0.05;
  WebViewState state(limits);
  state.OnPose("r", PoseAt(0.0, 0.0, 0.0, 0.0));
  state.OnPose("r", PoseAt(0.1, 0.01, 0.0, 0.0));  // under a step: not added
  EXPECT_EQ(state.trajectory_size("r"), 1u);
  for (int i = 1; i <= 30; ++i) state.OnPose("r", PoseAt(i, 0.1 * i, 0.0, 0.0));
  EXPECT_LE(state.trajectory_size("r"), 10u);
  EXPECT_GE(state.trajectory_size("r"), 5u);
  const json view = json::parse(state.ToJson(Time::FromSeconds(40.0)));
  const json& path = view["robots"]["r"]["trajectory"];
  EXPECT_EQ(path.front(), json::array({0.0, 0.0}));
  EXPECT_EQ(path.back(), json::array({3.0, 0.0}));
  state.OnPose("r", PoseAt(5.0, 9.0, 9.0, 0.0));  // older than the newest: not drawn
  EXPECT_EQ(json::parse(state.ToJson(Time::FromSeconds(40.0)))["robots"]["r"]["pose"]["x"], 3.0);
}

TEST(WebViewStateTest, AServiceUnheardPastTheDeadlineIsLostAndItsInputsAreSummed) {
  WebViewLimits limits;
  limits.health_deadline = Duration::Seconds(3);
  WebViewState state(limits);
  HealthReport report;
  report.service = "mrslam-estimator";
  report.state = ServiceState::kDegraded;
  report.message = "mrslam/lines: writer lost";
  InputHealth lines{"mrslam/lines", Time::Min(), 10, 2, 1, 3, false};
  InputHealth odometry{"mrslam/odometry", Time::Min(), 100, 1, 0, 0, true};
  InputHealth gyro{"mrslam/gyro", Time::Min(), 0, 0, 0, 0, false};  // never published
  report.inputs = {lines, odometry, gyro};
  state.OnHealth("wheelchair1", report, Time::FromSeconds(100.0));
  report.service = "mrslam-line-extractor";
  report.state = ServiceState::kOk;
  report.inputs = {};
  state.OnHealth("wheelchair1", report, Time::FromSeconds(98.0));

  json view = json::parse(state.ToJson(Time::FromSeconds(101.5)));
  ASSERT_EQ(view["services"].size(), 2u);
  const json& estimator = view["services"][0];
  EXPECT_EQ(estimator["service"], "mrslam-estimator");
  EXPECT_EQ(estimator["level"], "warn");
  EXPECT_EQ(estimator["deadline_misses"], 3);
  EXPECT_EQ(estimator["late"], 1);
  EXPECT_EQ(estimator["dropped"], 3);
  EXPECT_EQ(estimator["writers_lost"], json::array({"mrslam/lines"}));
  EXPECT_EQ(view["services"][1]["level"], "lost");  // 3.5 s unheard
  view = json::parse(state.ToJson(Time::FromSeconds(103.5)));
  EXPECT_EQ(view["services"][0]["level"], "lost");
}

TEST(WebServerTest, ListenAddressesAreCheckedWithAClearError) {
  std::string host;
  int port = -1;
  EXPECT_TRUE(ParseListenAddress("127.0.0.1:8480", &host, &port).ok());
  EXPECT_EQ(host, "127.0.0.1");
  EXPECT_EQ(port, 8480);
  EXPECT_THAT(ParseListenAddress("8480", &host, &port).message(), ::testing::HasSubstr("HOST:PORT"));
  EXPECT_THAT(ParseListenAddress("localhost:http", &host, &port).message(),
              ::testing::HasSubstr("0-65535"));
  EXPECT_FALSE(ParseListenAddress("localhost:70000", &host, &port).ok());
  EXPECT_FALSE(ParseListenAddress(":80", &host, &port).ok());
}

// Spins the service until `done` or 15 s.
bool SpinUntil(WebService& service, const std::function<bool()>& done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while (!done() && std::chrono::steady_clock::now() < until) {
    service.SpinOnce(Duration::Milliseconds(20));
  }
  return done();
}

TEST(WebServiceTest, ServesEveryRobotsPoseAndMapAsJsonAndAsEvents) {
  constexpr int kDomain = testing::kWebServiceDomain;
  WebOptions options;
  options.mutable_dds()->set_domain_id(kDomain);
  options.mutable_dds()->set_cyclone_config(testing::LoopbackConfig());
  options.set_listen("127.0.0.1:0");
  options.set_update_hz(10);
  dds::Participant participant(kDomain, testing::LoopbackConfig());
  WebService service(options, participant);
  ASSERT_GT(service.port(), 0);

  dds::Participant peer(kDomain, testing::LoopbackConfig());
  dds::Topic<mrslam_PoseEstimate> pose_topic(peer, dds::topics::kPose);
  dds::Topic<mrslam_LineMap> map_topic(peer, dds::topics::kMap);
  dds::Writer<mrslam_PoseEstimate> poses(peer, pose_topic);
  dds::Writer<mrslam_LineMap> maps(peer, map_topic);
  ASSERT_TRUE(SpinUntil(service, [&] { return poses.MatchedReaders() > 0 && maps.MatchedReaders() > 0; }));
  mrslam_PoseEstimate pose_msg;
  dds::ToIdl(PoseAt(1.0, 1.0, 2.0, 0.0), "wheelchair1", &pose_msg);
  ASSERT_TRUE(poses.Write(pose_msg).ok());
  dds::ToIdl(PoseAt(1.0, -3.0, 4.0, 0.0), "wheelchair2", &pose_msg);
  ASSERT_TRUE(poses.Write(pose_msg).ok());
  std::vector<mrslam_Landmark> storage;
  mrslam_LineMap map_msg;
  dds::ToIdl(OneWall(7), "wheelchair2", &storage, &map_msg);
  ASSERT_TRUE(maps.Write(map_msg).ok());

  httplib::Client client("127.0.0.1", service.port());
  json view;
  ASSERT_TRUE(SpinUntil(service, [&] {
    view = json::parse(service.StateJson());
    return view["robots"].size() == 2 && view["robots"]["wheelchair2"].contains("map");
  }));
  // Over HTTP, from the server's own thread.
  auto res = client.Get("/api/state");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
  view = json::parse(res->body);
  EXPECT_EQ(view["robots"]["wheelchair1"]["pose"]["x"], 1.0);
  EXPECT_EQ(view["robots"]["wheelchair2"]["pose"]["x"], -3.0);
  EXPECT_EQ(view["robots"]["wheelchair2"]["map"]["version"], 7);
  EXPECT_FALSE(view["robots"]["wheelchair1"].contains("map"));

  res = client.Get("/");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_THAT(res->body, ::testing::HasSubstr("<script src=\"/app.js\">"));
  // Nothing from outside the base station.
  EXPECT_THAT(res->body, ::testing::Not(::testing::HasSubstr("src=\"http")));
  EXPECT_THAT(res->body, ::testing::Not(::testing::HasSubstr("href=\"http")));
  res = client.Get("/app.js");
  ASSERT_TRUE(res);
  EXPECT_THAT(res->body, ::testing::HasSubstr("EventSource('/events')"));
  EXPECT_EQ(client.Get("/nothing-here")->status, 404);

  // Two events from the stream, a tenth of a second apart.
  std::string received;
  int events = 0;
  client.Get("/events", [&](const char* data, size_t n) {
    received.append(data, n);
    size_t at = 0;
    events = 0;
    while ((at = received.find("\n\n", at)) != std::string::npos) ++events, at += 2;
    return events < 2;  // then close
  });
  ASSERT_GE(events, 2);
  ASSERT_EQ(received.rfind("data: ", 0), 0u);
  const json first = json::parse(received.substr(6, received.find("\n\n") - 6));
  EXPECT_EQ(first["robots"].size(), 2u);
  service.Stop();
}

}  // namespace
}  // namespace mrslam
