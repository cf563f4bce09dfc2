#include "common/sim/simulator.h"

#include <algorithm>
#include <cmath>

#include "common/sim/path_follower.h"
#include "common/sim/sample_clock.h"
#include "common/sim/sensor_models.h"

namespace mrslam::sim {
namespace {

// Below this yaw rate the arc is integrated as a straight line (its first-order limit).
constexpr double kStraightYawRate = 1e-9;
// Native rates of the article's wheelchair (PAPER.md 5), used where a scenario is silent.
constexpr Duration kEncoderPeriod = Duration::Milliseconds(100);
constexpr Duration kEncoderJitter = Duration::Milliseconds(10);
constexpr Duration kGyroPeriod = Duration::Milliseconds(20);
constexpr Duration kGyroJitter = Duration::Milliseconds(1);
constexpr Duration kLaserPeriod = Duration::Milliseconds(400);
constexpr Duration kLaserJitter = Duration::Milliseconds(20);
// Time the run goes on standing still after the end of the path.
constexpr Duration kSettle = Duration::Milliseconds(1000);

Duration MicrosecondsOf(double seconds) {
  return Duration::Microseconds(std::max<int64_t>(1, std::llround(seconds * 1e6)));
}

void Count(const SampleClock::Tick& tick, SensorCounts* counts) {
  ++counts->sampled;
  if (tick.in_outage) {
    ++counts->silenced;
  } else if (!tick.delivered) {
    ++counts->dropped;
  }
}

}  // namespace

Pose2D IntegrateArc(const Pose2D& pose, double v, double w, double dt) {
  if (std::abs(w) < kStraightYawRate) {
    return Pose2D(pose.x + v * dt * std::cos(pose.theta + 0.5 * w * dt),
                  pose.y + v * dt * std::sin(pose.theta + 0.5 * w * dt), pose.theta + w * dt);
  }
  const double theta = pose.theta + w * dt;
  const double r = v / w;
  return Pose2D(pose.x + r * (std::sin(theta) - std::sin(pose.theta)),
                pose.y - r * (std::cos(theta) - std::cos(pose.theta)), theta);
}

Status Simulate(const Scenario& scenario, std::mt19937_64& rng, SimulationResult* result) {
  const ScenarioProto& proto = scenario.proto;
  const SensorOptions& sensors = proto.sensors();
  const Time start = Time::FromNanoseconds(0) + MicrosecondsOf(proto.start_time_s());
  const Time stop = start + MicrosecondsOf(proto.max_duration_s());

  SampleTiming encoder_timing, gyro_timing, laser_timing;
  Status status =
      TimingFromProto(sensors.encoders().has_timing() ? &sensors.encoders().timing() : nullptr,
                      kEncoderPeriod, kEncoderJitter, start, &encoder_timing);
  if (!status.ok()) return Status::Error("sensors.encoders." + status.message());
  status = TimingFromProto(sensors.gyro().has_timing() ? &sensors.gyro().timing() : nullptr,
                           kGyroPeriod, kGyroJitter, start, &gyro_timing);
  if (!status.ok()) return Status::Error("sensors.gyro." + status.message());
  status = TimingFromProto(sensors.laser().has_timing() ? &sensors.laser().timing() : nullptr,
                           kLaserPeriod, kLaserJitter, start, &laser_timing);
  if (!status.ok()) return Status::Error("sensors.laser." + status.message());

  // Fixed order of the generators: the run is a function of the seed.
  SampleClock encoder_clock(encoder_timing, start, rng);
  SampleClock gyro_clock(gyro_timing, start, rng);
  SampleClock laser_clock(laser_timing, start, rng);
  WheelEncoders encoders(sensors.encoders(), proto.robot(), rng);
  FibreOpticGyro gyro(sensors.gyro(), rng);
  LaserScanner laser(sensors.laser(), rng);

  const PathProto& path = proto.path();
  PathFollower follower(
      scenario.path,
      path.has_goal_theta() ? std::optional<double>(path.goal_theta()) : std::nullopt,
      proto.robot());

  if (sensors.encoders().odometry_starts_at_true_pose()) {
    encoders.ResetPose(Pose2D(path.start().x(), path.start().y(), path.start().theta()));
  }

  SimulationResult out;
  out.start = start;
  const Duration control_period = MicrosecondsOf(proto.robot().control_period_s());
  const Duration truth_period = MicrosecondsOf(proto.truth_period_s());
  Time now = start;
  Time next_truth = start;
  Time settle_until = Time::Max();
  Pose2D pose(path.start().x(), path.start().y(), path.start().theta());
  SpeedCommand command;
  const double half_base = 0.5 * encoders.true_wheelbase();

  // Moves the true state to `t` at the current command, feeding the encoders.
  auto advance_to = [&](Time t) {
    const double dt = SecondsBetween(now, t);
    if (dt <= 0.0) return;
    pose = IntegrateArc(pose, command.v, command.w, dt);
    encoders.Move((command.v - command.w * half_base) * dt,
                  (command.v + command.w * half_base) * dt);
    now = t;
  };
  auto truth_now = [&] { return TruthSample{now, pose, command.v, command.w}; };

  while (now < stop) {
    command = follower.Update(pose, control_period.seconds());
    const Time step_end = std::min(now + control_period, stop);
    for (;;) {
      const Time next_event =
          std::min({encoder_clock.next(), gyro_clock.next(), laser_clock.next(), next_truth});
      if (next_event >= step_end) break;
      advance_to(next_event);
      bool truth_recorded = false;
      auto record_truth = [&] {
        if (!truth_recorded) out.truth.push_back(truth_now());
        truth_recorded = true;
      };
      if (next_truth == now) {
        record_truth();
        next_truth = next_truth + truth_period;
      }
      if (encoder_clock.next() == now) {
        const SampleClock::Tick tick = encoder_clock.Pop();
        Count(tick, &out.encoder_counts);
        OdometrySample sample = encoders.Sample(now);  // integrates even when not delivered
        if (tick.delivered) out.odometry.push_back(std::move(sample));
        record_truth();
      }
      if (gyro_clock.next() == now) {
        const SampleClock::Tick tick = gyro_clock.Pop();
        Count(tick, &out.gyro_counts);
        if (tick.delivered) out.gyro.push_back(gyro.Sample(now, command.w));
        record_truth();
      }
      if (laser_clock.next() == now) {
        const SampleClock::Tick tick = laser_clock.Pop();
        Count(tick, &out.laser_counts);
        if (tick.delivered) {
          out.scans.push_back(laser.Scan(now, scenario.world, pose));
          out.truth_at_scans.push_back(truth_now());
        }
        record_truth();
      }
    }
    advance_to(step_end);
    if (follower.done() && settle_until == Time::Max()) settle_until = now + kSettle;
    if (now >= settle_until) {
      out.path_completed = true;
      break;
    }
  }
  out.end = now;
  *result = std::move(out);
  return Status::Ok();
}

}  // namespace mrslam::sim
