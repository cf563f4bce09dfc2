#include "common/io/recording.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <type_traits>

#include "common/io/atomic_file.h"
#include "common/io/map_file.h"

namespace mrslam {
namespace {

// Frames longer than this are taken as a damaged length field, not as a record: the
// largest payload (a map of tens of thousands of landmarks) is far smaller.
constexpr uint32_t kMaxFramePayload = 256u << 20;
// Resynchronisation reads the file in chunks of this size while it looks for a marker.
constexpr size_t kScanChunk = 64 << 10;

void PutU32(uint32_t v, std::string* out) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
uint32_t GetU32(std::string_view bytes, size_t offset) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(bytes[offset + i]);
  return v;
}
uint32_t Crc32(std::string_view bytes) {
  return static_cast<uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

std::string Frame(const std::string& payload) {
  std::string frame(kRecordingFrameMarker);
  PutU32(static_cast<uint32_t>(payload.size()), &frame);
  PutU32(Crc32(frame), &frame);
  PutU32(Crc32(payload), &frame);
  frame += payload;
  return frame;
}

io::Pose2DProto ToProto(const Pose2D& pose) {
  io::Pose2DProto proto;
  proto.set_x(pose.x);
  proto.set_y(pose.y);
  proto.set_theta(pose.theta);
  return proto;
}
Pose2D FromProto(const io::Pose2DProto& proto) { return {proto.x(), proto.y(), proto.theta()}; }
io::Vector2Proto ToProto(const Eigen::Vector2d& v) {
  io::Vector2Proto proto;
  proto.set_x(v.x());
  proto.set_y(v.y());
  return proto;
}
Eigen::Vector2d FromProto(const io::Vector2Proto& proto) { return {proto.x(), proto.y()}; }

void ToRecord(const OdometrySample& s, io::Record* r) {
  io::OdometryProto* p = r->mutable_odometry();
  if (s.wheel_speeds) *p->mutable_wheel_speeds() = ToProto(*s.wheel_speeds);
  if (s.velocity) *p->mutable_velocity() = ToProto(*s.velocity);
  if (s.odom_from_robot) *p->mutable_odom_from_robot() = ToProto(*s.odom_from_robot);
}
void ToRecord(const YawRateSample& s, io::Record* r) {
  r->mutable_yaw_rate()->set_yaw_rate(s.yaw_rate);
}
void ToRecord(const LaserScan& s, io::Record* r) {
  io::LaserScanProto* p = r->mutable_laser_scan();
  p->set_angle_min(s.angle_min);
  p->set_angle_increment(s.angle_increment);
  p->set_range_min(s.range_min);
  p->set_range_max(s.range_max);
  p->mutable_ranges()->Add(s.ranges.begin(), s.ranges.end());
  *p->mutable_robot_from_laser() = ToProto(s.robot_from_laser);
}
void ToRecord(const LineScan& s, io::Record* r) {
  io::LineScanProto* p = r->mutable_line_scan();
  p->set_scan_seq(s.scan_seq);
  *p->mutable_robot_from_laser() = ToProto(s.robot_from_laser);
  for (const LineFeature& line : s.lines) {
    io::LineFeatureProto* l = p->add_lines();
    l->set_rho(line.rho);
    l->set_theta(line.theta);
    for (int i = 0; i < 4; ++i) l->add_covariance(line.covariance(i / 2, i % 2));
    l->set_x1(line.first_point.x());
    l->set_y1(line.first_point.y());
    l->set_x2(line.last_point.x());
    l->set_y2(line.last_point.y());
    l->set_n_points(line.n_points);
  }
}
void ToRecord(const PoseEstimate& s, io::Record* r) {
  io::PoseEstimateProto* p = r->mutable_pose();
  *p->mutable_map_from_robot() = ToProto(s.map_from_robot);
  for (int i = 0; i < 9; ++i) p->add_covariance(s.covariance(i / 3, i % 3));
  p->set_n_eff(s.n_eff);
  p->set_n_particles(s.n_particles);
  p->set_n_landmarks(s.n_landmarks);
  p->set_kind(static_cast<uint32_t>(s.kind));
  p->set_status(static_cast<uint32_t>(s.status));
}
void ToRecord(const LineMap& s, io::Record* r) { *r->mutable_map() = LineMapToProto(s); }

uint64_t SeqOf(const SamplePayload& payload) {
  return std::visit(
      [](const auto& s) -> uint64_t {
        if constexpr (std::is_same_v<std::decay_t<decltype(s)>, LineMap>) {
          return s.version;
        } else {
          return s.seq;
        }
      },
      payload);
}

}  // namespace

Time RecordedSample::stamp() const {
  return std::visit([](const auto& s) { return s.stamp; }, payload);
}

const char* DefaultTopic(const SamplePayload& payload) {
  static constexpr const char* kTopics[] = {kOdometryTopic, kGyroTopic, kScanTopic,
                                            kLinesTopic,    kPoseTopic, kMapTopic};
  return kTopics[payload.index()];
}

RecordedSample MakeRecordedSample(SamplePayload payload) {
  RecordedSample sample;
  sample.topic = DefaultTopic(payload);
  sample.payload = std::move(payload);
  return sample;
}

io::Record SampleToRecord(const RecordedSample& sample) {
  io::Record record;
  record.set_topic(sample.topic);
  record.set_stamp_ns(sample.stamp().ns());
  record.set_seq(SeqOf(sample.payload));
  std::visit([&record](const auto& s) { ToRecord(s, &record); }, sample.payload);
  return record;
}

Status SampleFromRecord(const io::Record& record, RecordedSample* sample) {
  const Time stamp = Time::FromNanoseconds(record.stamp_ns());
  const uint64_t seq = record.seq();
  RecordedSample result;
  result.topic = record.topic();
  switch (record.payload_case()) {
    case io::Record::kOdometry: {
      const io::OdometryProto& p = record.odometry();
      OdometrySample s;
      s.stamp = stamp;
      s.seq = seq;
      if (p.has_wheel_speeds()) s.wheel_speeds = FromProto(p.wheel_speeds());
      if (p.has_velocity()) s.velocity = FromProto(p.velocity());
      if (p.has_odom_from_robot()) s.odom_from_robot = FromProto(p.odom_from_robot());
      result.payload = s;
      break;
    }
    case io::Record::kYawRate: {
      YawRateSample s;
      s.stamp = stamp;
      s.seq = seq;
      s.yaw_rate = record.yaw_rate().yaw_rate();
      result.payload = s;
      break;
    }
    case io::Record::kLaserScan: {
      const io::LaserScanProto& p = record.laser_scan();
      LaserScan s;
      s.stamp = stamp;
      s.seq = seq;
      s.angle_min = p.angle_min();
      s.angle_increment = p.angle_increment();
      s.range_min = p.range_min();
      s.range_max = p.range_max();
      s.ranges.assign(p.ranges().begin(), p.ranges().end());
      s.robot_from_laser = FromProto(p.robot_from_laser());
      PutBeamsInBearingOrder(&s);
      result.payload = std::move(s);
      break;
    }
    case io::Record::kLineScan: {
      const io::LineScanProto& p = record.line_scan();
      LineScan s;
      s.stamp = stamp;
      s.seq = seq;
      s.scan_seq = p.scan_seq();
      s.robot_from_laser = FromProto(p.robot_from_laser());
      for (int i = 0; i < p.lines_size(); ++i) {
        const io::LineFeatureProto& l = p.lines(i);
        if (l.covariance_size() != 4) {
          return Status::Error("line " + std::to_string(i) + " has " +
                               std::to_string(l.covariance_size()) +
                               " covariance values, expected 4");
        }
        LineFeature line;
        line.rho = l.rho();
        line.theta = l.theta();
        line.covariance << l.covariance(0), l.covariance(1), l.covariance(2), l.covariance(3);
        line.first_point = {l.x1(), l.y1()};
        line.last_point = {l.x2(), l.y2()};
        line.n_points = l.n_points();
        s.lines.push_back(line);
      }
      result.payload = std::move(s);
      break;
    }
    case io::Record::kPose: {
      const io::PoseEstimateProto& p = record.pose();
      if (p.covariance_size() != 9) {
        return Status::Error("pose has " + std::to_string(p.covariance_size()) +
                             " covariance values, expected 9");
      }
      if (p.kind() > 1 || p.status() > 3) return Status::Error("pose kind or status out of range");
      PoseEstimate s;
      s.stamp = stamp;
      s.seq = seq;
      s.map_from_robot = FromProto(p.map_from_robot());
      for (int i = 0; i < 9; ++i) s.covariance(i / 3, i % 3) = p.covariance(i);
      s.n_eff = p.n_eff();
      s.n_particles = p.n_particles();
      s.n_landmarks = p.n_landmarks();
      s.kind = static_cast<PoseKind>(p.kind());
      s.status = static_cast<EstimatorStatus>(p.status());
      result.payload = s;
      break;
    }
    case io::Record::kMap: {
      LineMap map;
      Status status = LineMapFromProto(record.map(), &map);
      if (!status.ok()) return Status::Error("map: " + status.message());
      result.payload = std::move(map);
      break;
    }
    case io::Record::PAYLOAD_NOT_SET:
      return Status::Error("record on topic \"" + record.topic() +
                           "\" has no payload this program knows (newer schema?)");
  }
  *sample = std::move(result);
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------
// Writer

Status RecordingWriter::Open(const std::string& path, io::RecordingHeader header,
                             std::unique_ptr<RecordingWriter>* writer) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Status::Error(ErrnoText("cannot create recording", path));
  std::unique_ptr<RecordingWriter> result(new RecordingWriter(fd, path));
  header.set_schema_version(kRecordingSchemaVersion);
  std::string start(kRecordingMagic);
  std::string payload;
  header.SerializeToString(&payload);
  start += Frame(payload);
  Status status = result->WriteFrame(start);
  if (!status.ok()) return status;
  *writer = std::move(result);
  return Status::Ok();
}

RecordingWriter::~RecordingWriter() {
  if (fd_ >= 0) ::close(fd_);
}

Status RecordingWriter::WriteFrame(const std::string& bytes) {
  if (fd_ < 0) return Status::Error("recording " + path_ + " is closed");
  std::string_view rest = bytes;
  while (!rest.empty()) {
    const ssize_t n = ::write(fd_, rest.data(), rest.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return Status::Error(ErrnoText("cannot write recording", path_));
    }
    rest.remove_prefix(static_cast<size_t>(n));
  }
  bytes_written_ += bytes.size();
  return Status::Ok();
}

Status RecordingWriter::WriteRecord(const io::Record& record) {
  std::string payload;
  record.SerializeToString(&payload);
  if (payload.size() > kMaxFramePayload) {
    return Status::Error("record of " + std::to_string(payload.size()) +
                         " bytes is larger than a recording frame may be");
  }
  Status status = WriteFrame(Frame(payload));
  if (status.ok()) ++records_written_;
  return status;
}

Status RecordingWriter::Write(const RecordedSample& sample) {
  return WriteRecord(SampleToRecord(sample));
}

Status RecordingWriter::Sync() {
  if (fd_ < 0) return Status::Error("recording " + path_ + " is closed");
  if (::fsync(fd_) != 0) return Status::Error(ErrnoText("cannot fsync recording", path_));
  return Status::Ok();
}

Status RecordingWriter::Close() {
  if (fd_ < 0) return Status::Ok();
  Status status = Sync();
  if (::close(fd_) != 0 && status.ok()) {
    status = Status::Error(ErrnoText("cannot close recording", path_));
  }
  fd_ = -1;
  return status;
}

// ---------------------------------------------------------------------------------------
// Reader

std::string DescribeDamage(const RecordingDamage& damage) {
  std::ostringstream os;
  os << (damage.kind == RecordingDamage::Kind::kTorn ? "torn" : "corrupt") << " at byte offset "
     << damage.offset << " (" << damage.length << " bytes skipped): " << damage.what;
  return os.str();
}

Status RecordingReader::Open(const std::string& path, std::unique_ptr<RecordingReader>* reader) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return Status::Error(ErrnoText("cannot open recording", path));
  struct stat info {};
  if (::fstat(::fileno(file), &info) != 0) {
    std::fclose(file);
    return Status::Error(ErrnoText("cannot stat recording", path));
  }
  std::unique_ptr<RecordingReader> result(
      new RecordingReader(file, path, static_cast<uint64_t>(info.st_size)));
  std::string magic;
  if (!result->ReadAt(0, kRecordingMagic.size(), &magic) || magic != kRecordingMagic) {
    return Status::Error(path + ": not a recording (bad magic: expected \"MRSLREC\\n\")");
  }
  std::string payload;
  uint32_t length = 0;
  const uint64_t at = kRecordingMagic.size();
  const FrameCheck check = result->CheckFrame(at, &payload, &length);
  if (check == FrameCheck::kOk && result->header_.ParseFromString(payload)) {
    if (result->header_.schema_version() != kRecordingSchemaVersion) {
      return Status::Error(
          path + ": recording schema version " + std::to_string(result->header_.schema_version()) +
          ", this program reads version " + std::to_string(kRecordingSchemaVersion));
    }
    result->position_ = at + kRecordingFrameHeaderSize + length;
  } else if (check == FrameCheck::kTorn) {
    return Status::Error(path + ": the recording header at byte offset " + std::to_string(at) +
                         " is truncated: the file holds no record");
  } else {
    // A damaged header costs itself only: the records are self-describing, read as this
    // program's schema (a record of another schema fails to convert and is reported).
    result->header_.Clear();
    result->header_.set_schema_version(kRecordingSchemaVersion);
    const uint64_t next = check == FrameCheck::kBadPayload || check == FrameCheck::kOk
                              ? at + kRecordingFrameHeaderSize + length
                              : result->Resynchronise(at);
    result->damage_.push_back({RecordingDamage::Kind::kCorrupt, at, next - at,
                               "damaged recording header (read as schema version " +
                                   std::to_string(kRecordingSchemaVersion) + ")"});
    result->position_ = next;
  }
  *reader = std::move(result);
  return Status::Ok();
}

RecordingReader::~RecordingReader() {
  if (file_ != nullptr) std::fclose(file_);
}

bool RecordingReader::ReadAt(uint64_t offset, size_t n, std::string* out) {
  out->resize(n);
  if (n == 0) return true;
  if (offset + n > size_) return false;
  if (::fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0 ||
      std::fread(out->data(), 1, n, file_) != n) {
    read_error_ = Status::Error(ErrnoText("cannot read", path_) + " at byte offset " +
                                std::to_string(offset));
    return false;
  }
  return true;
}

RecordingReader::FrameCheck RecordingReader::CheckFrame(uint64_t offset, std::string* payload,
                                                        uint32_t* length) {
  std::string head;
  if (offset + kRecordingFrameHeaderSize > size_) {
    // Too short for a frame header: the writer died here, unless these bytes are not even
    // the start of a frame.
    ReadAt(offset, size_ - offset, &head);
    const size_t n = std::min(head.size(), kRecordingFrameMarker.size());
    return head.compare(0, n, kRecordingFrameMarker.substr(0, n)) == 0 ? FrameCheck::kTorn
                                                                       : FrameCheck::kBadHeader;
  }
  if (!ReadAt(offset, kRecordingFrameHeaderSize, &head)) return FrameCheck::kBadHeader;
  if (head.compare(0, 4, kRecordingFrameMarker) != 0 ||
      GetU32(head, 8) != Crc32(std::string_view(head).substr(0, 8))) {
    return FrameCheck::kBadHeader;
  }
  *length = GetU32(head, 4);
  if (*length > kMaxFramePayload) return FrameCheck::kBadHeader;
  if (offset + kRecordingFrameHeaderSize + *length > size_) return FrameCheck::kTorn;
  if (!ReadAt(offset + kRecordingFrameHeaderSize, *length, payload)) {
    return FrameCheck::kBadHeader;
  }
  return Crc32(*payload) == GetU32(head, 12) ? FrameCheck::kOk : FrameCheck::kBadPayload;
}

uint64_t RecordingReader::Resynchronise(uint64_t offset) {
  std::string chunk, payload;
  uint64_t start = offset + 1;
  while (start + kRecordingFrameMarker.size() <= size_) {
    const size_t n = static_cast<size_t>(std::min<uint64_t>(kScanChunk, size_ - start));
    if (!ReadAt(start, n, &chunk)) return size_;
    for (size_t at = chunk.find(kRecordingFrameMarker[0]); at != std::string::npos;
         at = chunk.find(kRecordingFrameMarker[0], at + 1)) {
      uint32_t length = 0;
      const FrameCheck check = CheckFrame(start + at, &payload, &length);
      // A torn frame at the end is still a frame boundary: the caller reports it as torn.
      if (check == FrameCheck::kOk || check == FrameCheck::kTorn) return start + at;
    }
    // Overlap by the marker length so that a marker across two chunks is found.
    if (start + n >= size_) break;
    start += n - (kRecordingFrameMarker.size() - 1);
  }
  return size_;
}

bool RecordingReader::NextRecord(io::Record* record, uint64_t* offset) {
  std::string payload;
  while (position_ < size_ && read_error_.ok()) {
    const uint64_t at = position_;
    uint32_t length = 0;
    switch (CheckFrame(at, &payload, &length)) {
      case FrameCheck::kTorn:
        damage_.push_back({RecordingDamage::Kind::kTorn, at, size_ - at,
                           "the file ends inside this record (writer stopped mid-record)"});
        position_ = size_;
        return false;
      case FrameCheck::kBadHeader: {
        const uint64_t next = Resynchronise(at);
        damage_.push_back({RecordingDamage::Kind::kCorrupt, at, next - at,
                           next < size_ ? "damaged frame header; resynchronised at byte offset " +
                                              std::to_string(next)
                                        : std::string("damaged frame header; no intact record "
                                                      "after it")});
        position_ = next;
        continue;
      }
      case FrameCheck::kBadPayload:
        damage_.push_back({RecordingDamage::Kind::kCorrupt, at, kRecordingFrameHeaderSize + length,
                           "payload CRC-32 mismatch"});
        position_ = at + kRecordingFrameHeaderSize + length;
        continue;
      case FrameCheck::kOk:
        position_ = at + kRecordingFrameHeaderSize + length;
        if (!record->ParseFromString(payload)) {
          damage_.push_back({RecordingDamage::Kind::kCorrupt, at,
                             kRecordingFrameHeaderSize + length,
                             "intact frame whose payload is not a mrslam.io.Record"});
          continue;
        }
        if (offset != nullptr) *offset = at;
        return true;
    }
  }
  return false;
}

bool RecordingReader::Next(RecordedSample* sample) {
  io::Record record;
  uint64_t at = 0;
  while (NextRecord(&record, &at)) {
    Status status = SampleFromRecord(record, sample);
    if (status.ok()) return true;
    damage_.push_back({RecordingDamage::Kind::kCorrupt, at, position_ - at, status.message()});
  }
  return false;
}

Status ReadRecordingFile(const std::string& path, Recording* recording) {
  std::unique_ptr<RecordingReader> reader;
  Status status = RecordingReader::Open(path, &reader);
  if (!status.ok()) return status;
  Recording result;
  result.header = reader->header();
  // A frame written twice (the same topic, seq and stamp) is kept once; a sample stamped
  // before the one before it on its topic came out of order (a topic has one writer, in
  // order): kept, counted, for the loader sorts by stamp.
  std::set<std::tuple<std::string, uint64_t, int64_t>> seen;
  std::map<std::string, Time> newest;
  RecordedSample sample;
  while (reader->Next(&sample)) {
    const Time stamp = sample.stamp();
    if (!seen.insert({sample.topic, SeqOf(sample.payload), stamp.ns()}).second) {
      ++result.duplicates;
      continue;
    }
    auto [it, first] = newest.try_emplace(sample.topic, stamp);
    if (!first) {
      if (stamp < it->second) {
        ++result.reordered;
      } else {
        it->second = stamp;
      }
    }
    result.samples.push_back(std::move(sample));
  }
  if (!reader->read_error().ok()) return reader->read_error();
  result.damage = reader->damage();
  *recording = std::move(result);
  return Status::Ok();
}

}  // namespace mrslam
