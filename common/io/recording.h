#ifndef MRSLAM_COMMON_IO_RECORDING_H_
#define MRSLAM_COMMON_IO_RECORDING_H_

// The project's recording format (`.rec`): a stream of timestamped samples, written one
// record at a time and readable after a crash.
//
// File layout (integers little endian):
//   "MRSLREC\n"                              8 bytes, file magic
//   frame(RecordingHeader)                   names the schema version
//   frame(Record) ...                        one per sample, in the order written
// frame = marker "\xA5REC" (4) | payload length N (uint32) | CRC-32 of marker+length (4)
//         | CRC-32 of the payload (4) | N payload bytes (serialized Protobuf)
//
// Damage handling (documented contract):
// - A torn last frame (the file ends inside it: the writer died mid-record) is detected,
//   reported as "torn" with its byte offset and skipped; every record before it is kept.
// - A damaged frame (bit flip: bad marker, a header or payload CRC mismatch, an unparsable
//   or invalid payload) is reported with the byte offset of the frame where it was found.
//   The reader then RESYNCHRONISES: if the frame header was intact it skips exactly that
//   frame; otherwise it scans forward for the next marker that starts a frame whose both
//   CRCs check, reports the skipped byte range, and carries on from there. So every intact
//   record before and after the damage is kept.
// - A damaged header frame costs only itself: it is reported and the records after it are
//   read as this program's schema version.
// - ReadRecordingFile keeps a frame written twice (same topic, seq and stamp) once and
//   counts it, and counts samples out of stamp order on their topic.
// The reader reads the file size when opened: a file still being written is read up to that
// size.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "common/io/recording.pb.h"
#include "common/map/line_map.h"
#include "common/sensor/pose_estimate.h"
#include "common/sensor/sensor_data.h"
#include "common/status/status.h"

namespace mrslam {

inline constexpr uint32_t kRecordingSchemaVersion = 1;
inline constexpr std::string_view kRecordingMagic{"MRSLREC\n", 8};
inline constexpr std::string_view kRecordingFrameMarker{"\xA5REC", 4};
inline constexpr size_t kRecordingFrameHeaderSize = 16;

// DESIGN.md topic names, used as the default topic of each payload type.
inline constexpr char kOdometryTopic[] = "mrslam/odometry";
inline constexpr char kGyroTopic[] = "mrslam/gyro";
inline constexpr char kScanTopic[] = "mrslam/scan";
inline constexpr char kLinesTopic[] = "mrslam/lines";
inline constexpr char kPoseTopic[] = "mrslam/pose";
inline constexpr char kMapTopic[] = "mrslam/map";

using SamplePayload =
    std::variant<OdometrySample, YawRateSample, LaserScan, LineScan, PoseEstimate, LineMap>;

// One sample of a recording. The stamp (and seq) live in the payload struct.
struct RecordedSample {
  std::string topic;
  SamplePayload payload;

  Time stamp() const;
};

// A sample on its payload type's default topic.
RecordedSample MakeRecordedSample(SamplePayload payload);
const char* DefaultTopic(const SamplePayload& payload);

// Conversions at the edge. SampleFromRecord checks sizes (covariances) and validates maps;
// an unknown payload (e.g. from a newer schema) is an error.
io::Record SampleToRecord(const RecordedSample& sample);
Status SampleFromRecord(const io::Record& record, RecordedSample* sample);

// Appends records to a new file. Each Write hands the whole frame to the operating system
// in one go, so a crash of the writing process loses at most the record being written; Sync
// also survives power loss. Thread-compatible.
class RecordingWriter {
 public:
  // Creates (or truncates) `path` and writes the file magic and `header` (its
  // schema_version is set here).
  static Status Open(const std::string& path, io::RecordingHeader header,
                     std::unique_ptr<RecordingWriter>* writer);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  Status Write(const RecordedSample& sample);
  Status WriteRecord(const io::Record& record);
  Status Sync();   // fsync
  Status Close();  // fsync and close; later writes fail
  uint64_t records_written() const { return records_written_; }
  uint64_t bytes_written() const { return bytes_written_; }

 private:
  RecordingWriter(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  Status WriteFrame(const std::string& payload);

  int fd_ = -1;
  std::string path_;
  uint64_t records_written_ = 0;
  uint64_t bytes_written_ = 0;
};

// Something the reader skipped: where (byte offset from the start of the file), how many
// bytes, and why.
struct RecordingDamage {
  enum class Kind { kTorn, kCorrupt };
  Kind kind = Kind::kCorrupt;
  uint64_t offset = 0;
  uint64_t length = 0;
  std::string what;
};

std::string DescribeDamage(const RecordingDamage& damage);

// Streams the records of a file, skipping and reporting damage (see the top of this
// file). Thread-compatible.
class RecordingReader {
 public:
  // Fails when the file cannot be opened, is not a recording (bad magic), has a damaged
  // header frame, or a schema version this program does not read.
  static Status Open(const std::string& path, std::unique_ptr<RecordingReader>* reader);
  ~RecordingReader();
  RecordingReader(const RecordingReader&) = delete;
  RecordingReader& operator=(const RecordingReader&) = delete;

  const io::RecordingHeader& header() const { return header_; }

  // The next intact record; false at the end of the file (or on a read error, see
  // read_error()). Damage met on the way is appended to damage().
  bool NextRecord(io::Record* record, uint64_t* offset = nullptr);
  // As NextRecord, converted; a record that does not convert is reported as damage.
  bool Next(RecordedSample* sample);

  const std::vector<RecordingDamage>& damage() const { return damage_; }
  const Status& read_error() const { return read_error_; }
  uint64_t file_size() const { return size_; }

 private:
  enum class FrameCheck { kOk, kTorn, kBadHeader, kBadPayload };
  RecordingReader(std::FILE* file, std::string path, uint64_t size)
      : file_(file), path_(std::move(path)), size_(size) {}
  bool ReadAt(uint64_t offset, size_t n, std::string* out);
  // Checks the frame at `offset`; on kOk fills its payload. `length` gets the frame's
  // payload length when the frame header is intact.
  FrameCheck CheckFrame(uint64_t offset, std::string* payload, uint32_t* length);
  // Offset of the next intact frame after `offset`, or size_ when there is none.
  uint64_t Resynchronise(uint64_t offset);

  std::FILE* file_ = nullptr;
  std::string path_;
  uint64_t size_ = 0;
  uint64_t position_ = 0;
  io::RecordingHeader header_;
  std::vector<RecordingDamage> damage_;
  Status read_error_;
};

// Reads a whole recording.
struct Recording {
  io::RecordingHeader header;
  std::vector<RecordedSample> samples;
  std::vector<RecordingDamage> damage;
  uint64_t duplicates = 0;  // frames written twice (topic, seq, stamp): kept once
  uint64_t reordered = 0;   // samples stamped before the previous one on their topic: kept
};
Status ReadRecordingFile(const std::string& path, Recording* recording);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_IO_RECORDING_H_
