#include "services/map_server/map_server_service.h"


#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/dds/conversions.h"
#include "common/dds/matched_writers.h"
#include "common/io/map_file.h"
#include "common/plot/svg_plot.h"

namespace mrslam {
namespace {
const char* kMapUpdate = dds::topics::kMapUpdate.name;
const char* kPose = dds::topics::kPose.name;
}  // namespace

MapServerService::MapServerService(const MapServerOptions& options,
                                   const dds::Participant& participant)
    : options_(options),
      robot_id_(options.dds().robot_id()),
      map_topic_(participant, dds::topics::kMap, options.dds().topic_prefix()),
      map_update_topic_(participant, dds::topics::kMapUpdate, options.dds().topic_prefix()),
      pose_topic_(participant, dds::topics::kPose, options.dds().topic_prefix()),
      map_writer_(participant, map_topic_),
      map_update_reader_(participant, map_update_topic_, robot_id_),
      pose_reader_(participant, pose_topic_, robot_id_),
      reactor_(participant),
      health_(participant, options.dds().topic_prefix(), robot_id_, "mrslam-map-server",
              Duration::Seconds(options.health_period_s())) {
  const bool mapping = options.mode() == MapServerOptions::MAPPING;
  if (std::filesystem::exists(options.map_file())) {
    LineMap loaded;
    const Status status = LoadLineMapFile(options.map_file(), &loaded);
    if (!status.ok()) {
      // A corrupt map is never overwritten silently: the operator decides.
      throw std::runtime_error(status.message() + " (move it away to start a new map)");
    }
    spdlog::info("loaded {} (version {}, {} landmarks)", options.map_file(), loaded.version,
                 loaded.landmarks.size());
    map_ = std::move(loaded);
  } else if (!mapping) {
    throw std::runtime_error(options.map_file() + ": no such map file to serve");
  }
  if (mapping) {
    monitor_.AddInput(kMapUpdate, /*required=*/false);
    reactor_.OnData(map_update_reader_,
                    [this](const mrslam_LineMap& m, const dds_sample_info_t& i) { OnMapUpdate(m, i); });
    reactor_.OnLivelinessChanged(map_update_reader_.handle(),
                                 [this](const dds_liveliness_changed_status_t& s) {
                                   monitor_.OnWriterAlive(kMapUpdate, s.alive_count > 0);
                                 });
  }
  monitor_.AddInput(kPose, /*required=*/false);
  reactor_.OnLivelinessChanged(pose_reader_.handle(),
                               [this](const dds_liveliness_changed_status_t& s) {
                                 monitor_.OnWriterAlive(kPose, s.alive_count > 0);
                               });
  reactor_.OnData(pose_reader_,
                  [this](const mrslam_PoseEstimate& m, const dds_sample_info_t&) { OnPose(m); });
  incompatible_qos_.WatchWriter(map_writer_.handle(), map_topic_.name());
  incompatible_qos_.WatchReader(map_update_reader_.handle(), map_update_topic_.name());
  incompatible_qos_.WatchReader(pose_reader_.handle(), pose_topic_.name());
  if (map_) Publish();
  PublishHealth(true);
}

void MapServerService::Refuse(const std::string& why) {
  ++refused_updates_;
  monitor_.OnDropped(kMapUpdate);
  last_error_ = "refused a map update: " + why;
  spdlog::warn("{}", last_error_);
}

bool MapServerService::FromMapOwner(dds_instance_handle_t writer) {
  if (owner_ && *owner_ != writer && dds::IsMatchedWriter(map_update_reader_.handle(), *owner_)) {
    return false;
  }
  owner_ = writer;  // the first, or the one after the owner is gone (a restarted estimator)
  return true;
}

void MapServerService::OnMapUpdate(const mrslam_LineMap& msg, const dds_sample_info_t& info) {
  LineMap update;
  Status status = dds::FromIdl(msg, &update);
  if (status.ok()) status = ValidateLineMap(update);
  if (!status.ok()) {
    monitor_.OnDropped(kMapUpdate);
    spdlog::warn("dropped a map update: {}", status.message());
    return;
  }
  if (map_ && update.version > map_->version + static_cast<uint64_t>(options_.max_version_jump())) {
    Refuse("version " + std::to_string(update.version) + " jumps more than " +
           std::to_string(options_.max_version_jump()) + " past the served " +
           std::to_string(map_->version));
    return;
  }
  if (!FromMapOwner(info.publication_handle)) {
    Refuse("from a second writer of this robot's map updates, while the estimator's is alive");
    return;
  }
  monitor_.OnSample(kMapUpdate, update.stamp);
  // A restarted estimator starts again at version 1 with a new map: take it (its stamp is
  // newer); an old version of the current run arriving late is ignored.
  if (map_ && update.version <= map_->version && update.stamp <= map_->stamp) {
    monitor_.OnLate(kMapUpdate);
    return;
  }
  map_ = std::move(update);
  dirty_ = true;
  Publish();
  if (++versions_since_save_ >= static_cast<uint64_t>(options_.save_every())) Save();
  if (options_.svg_every() > 0 &&
      ++versions_since_svg_ >= static_cast<uint64_t>(options_.svg_every())) {
    WriteSvg();
  }
}

void MapServerService::OnPose(const mrslam_PoseEstimate& msg) {
  PoseEstimate pose;
  if (!dds::FromIdl(msg, &pose).ok()) {
    monitor_.OnDropped(kPose);
    return;
  }
  monitor_.OnSample(kPose, pose.stamp);
  if (options_.svg_with_poses() && pose.kind == PoseKind::kUpdated) {
    poses_.push_back(pose.map_from_robot.translation());
  }
}

void MapServerService::Publish() {
  mrslam_LineMap msg;
  dds::ToIdl(*map_, robot_id_, &storage_, &msg);
  const Status status = map_writer_.Write(msg);
  if (!status.ok()) spdlog::warn("{}", status.message());
}

void MapServerService::Save() {
  versions_since_save_ = 0;
  if (!map_ || !dirty_ || options_.mode() != MapServerOptions::MAPPING) return;
  const std::filesystem::path parent = std::filesystem::path(options_.map_file()).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  const Status status = SaveLineMapFile(*map_, options_.map_file());
  if (!status.ok()) {
    last_error_ = status.message();
    spdlog::error("saving the map: {}", status.message());
    return;
  }
  dirty_ = false;
  ++saves_;
  last_error_.clear();
}

void MapServerService::WriteSvg() {
  versions_since_svg_ = 0;
  if (options_.svg_file().empty() || !map_) return;
  plot::SvgPlotOptions plot_options;
  plot_options.title = "mrslam map v" + std::to_string(map_->version) + ", " +
                       std::to_string(map_->landmarks.size()) + " lines";
  plot::SvgPlot plot(plot_options);
  std::vector<plot::Segment> segments;
  for (const MapLandmark& l : map_->landmarks) segments.push_back({l.first_point, l.last_point});
  plot.AddSegments(segments, "map lines");
  if (!poses_.empty()) plot.AddPolyline(poses_, "estimated poses", plot.NextColor());
  const std::string tmp = options_.svg_file() + ".tmp";
  {
    std::ofstream out(tmp);
    out << plot.Render();
    if (!out) {
      spdlog::error("{}: cannot write", tmp);
      return;
    }
  }
  std::filesystem::rename(tmp, options_.svg_file());
}

void MapServerService::PublishHealth(bool force) {
  HealthReport report;
  report.state = last_error_.empty() ? ServiceState::kOk : ServiceState::kDegraded;
  report.message =
      last_error_.empty()
          ? (map_ ? "serving map version " + std::to_string(map_->version) : "no map yet")
          : last_error_;
  report.inputs = monitor_.Inputs();
  report.metrics = {{"map_version", map_ ? static_cast<double>(map_->version) : 0.0},
                    {"refused_updates", static_cast<double>(refused_updates_)},
                    {"landmarks", map_ ? static_cast<double>(map_->landmarks.size()) : 0.0},
                    {"saves", static_cast<double>(saves_)}};
  for (const auto& m : incompatible_qos_.Metrics()) report.metrics.push_back(m);
  health_.MaybePublish(report, WallClockNow(), force);
}

void MapServerService::SpinOnce(Duration timeout) {
  reactor_.WaitAndDispatch(timeout);
  PublishHealth(false);
}

void MapServerService::Run() {
  while (!reactor_.stopped()) SpinOnce(Duration::Milliseconds(100));
  Save();
  WriteSvg();
  if (map_) {
    spdlog::info("map version {} ({} landmarks) in {}", map_->version, map_->landmarks.size(),
                 options_.map_file());
  }
  HealthReport report;
  report.state = ServiceState::kStopping;
  health_.MaybePublish(report, WallClockNow(), true);
}

}  // namespace mrslam
