#include "common/io/map_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "common/geometry/angle.h"
#include "common/io/atomic_file.h"

namespace mrslam {
namespace {

// Relative tolerance for the symmetry and positive semi-definiteness of a covariance: the
// values went through text or arithmetic, so exact zeros are not expected.
constexpr double kCovarianceTolerance = 1e-9;
// Angles at the wrap boundary may be a rounding step past pi.
constexpr double kThetaTolerance = 1e-12;

void PutU32(uint32_t v, std::string* out) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void PutU64(uint64_t v, std::string* out) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
uint64_t GetLittleEndian(std::string_view bytes, size_t offset, int size) {
  uint64_t v = 0;
  for (int i = size - 1; i >= 0; --i) {
    v = (v << 8) | static_cast<uint8_t>(bytes[offset + i]);
  }
  return v;
}
uint32_t Crc32(std::string_view bytes) {
  return static_cast<uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

std::string Describe(size_t index, const MapLandmark& landmark) {
  std::ostringstream os;
  os << "landmark " << index << " (id " << landmark.id << ")";
  return os.str();
}

bool AllFinite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

io::LineMapProto LineMapToProto(const LineMap& map) {
  io::LineMapProto proto;
  proto.set_schema_version(kLineMapSchemaVersion);
  proto.set_stamp_ns(map.stamp.ns());
  proto.set_version(map.version);
  proto.set_frame_id(map.frame_id);
  for (const MapLandmark& landmark : map.landmarks) {
    io::LineLandmarkProto* out = proto.add_landmarks();
    out->set_id(landmark.id);
    out->set_rho(landmark.line.rho);
    out->set_theta(landmark.line.theta);
    out->add_covariance(landmark.covariance(0, 0));
    out->add_covariance(landmark.covariance(0, 1));
    out->add_covariance(landmark.covariance(1, 0));
    out->add_covariance(landmark.covariance(1, 1));
    out->set_x1(landmark.first_point.x());
    out->set_y1(landmark.first_point.y());
    out->set_x2(landmark.last_point.x());
    out->set_y2(landmark.last_point.y());
    out->set_hits(landmark.hits);
    out->set_misses(landmark.misses);
    out->set_existence(landmark.existence);
  }
  return proto;
}

Status LineMapFromProto(const io::LineMapProto& proto, LineMap* map) {
  if (proto.schema_version() != kLineMapSchemaVersion) {
    return Status::Error("line map schema version " + std::to_string(proto.schema_version()) +
                         " is not the supported version " + std::to_string(kLineMapSchemaVersion));
  }
  LineMap result;
  result.stamp = Time::FromNanoseconds(proto.stamp_ns());
  result.version = proto.version();
  result.frame_id = proto.frame_id();
  result.landmarks.reserve(proto.landmarks_size());
  for (int i = 0; i < proto.landmarks_size(); ++i) {
    const io::LineLandmarkProto& in = proto.landmarks(i);
    if (in.covariance_size() != 4) {
      return Status::Error("landmark " + std::to_string(i) + " (id " + std::to_string(in.id()) +
                           "): covariance has " + std::to_string(in.covariance_size()) +
                           " values, expected 4 (rr, rt, tr, tt)");
    }
    MapLandmark landmark;
    landmark.id = in.id();
    // Not CanonicalLine: a non-canonical line in a file is reported, not silently flipped
    // (flipping would also have to flip the covariance's cross term).
    landmark.line.rho = in.rho();
    landmark.line.theta = in.theta();
    landmark.covariance << in.covariance(0), in.covariance(1), in.covariance(2), in.covariance(3);
    landmark.first_point = {in.x1(), in.y1()};
    landmark.last_point = {in.x2(), in.y2()};
    landmark.hits = in.hits();
    landmark.misses = in.misses();
    landmark.existence = in.existence();
    result.landmarks.push_back(landmark);
  }
  Status valid = ValidateLineMap(result);
  if (!valid.ok()) return valid;
  *map = std::move(result);
  return Status::Ok();
}

Status ValidateLineMap(const LineMap& map) {
  if (map.frame_id.empty()) return Status::Error("line map has no frame_id");
  std::unordered_map<uint64_t, size_t> index_of_id;
  for (size_t i = 0; i < map.landmarks.size(); ++i) {
    const MapLandmark& l = map.landmarks[i];
    const Eigen::Matrix2d& c = l.covariance;
    if (!AllFinite({l.line.rho, l.line.theta})) {
      return Status::Error(Describe(i, l) + ": line (rho, theta) is not finite (NaN or inf)");
    }
    if (!AllFinite({c(0, 0), c(0, 1), c(1, 0), c(1, 1)})) {
      return Status::Error(Describe(i, l) + ": covariance is not finite (NaN or inf)");
    }
    if (!AllFinite({l.first_point.x(), l.first_point.y(), l.last_point.x(), l.last_point.y()})) {
      return Status::Error(Describe(i, l) + ": end points are not finite (NaN or inf)");
    }
    if (!std::isfinite(l.existence) || l.existence < 0.0 || l.existence > 1.0) {
      return Status::Error(Describe(i, l) + ": existence " + std::to_string(l.existence) +
                           " is outside [0, 1]");
    }
    if (l.line.rho < 0.0 || std::abs(l.line.theta) > kPi + kThetaTolerance ||
        l.line.theta <= -kPi) {
      return Status::Error(Describe(i, l) +
                           ": line is not canonical (needs rho >= 0, theta in (-pi, pi]); rho " +
                           std::to_string(l.line.rho) + ", theta " + std::to_string(l.line.theta));
    }
    const double scale = std::max({std::abs(c(0, 0)), std::abs(c(1, 1)), 1e-300});
    if (std::abs(c(0, 1) - c(1, 0)) > kCovarianceTolerance * scale) {
      return Status::Error(Describe(i, l) + ": covariance is not symmetric");
    }
    const double det = c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0);
    if (c(0, 0) < 0.0 || c(1, 1) < 0.0 || det < -kCovarianceTolerance * scale * scale) {
      return Status::Error(Describe(i, l) +
                           ": covariance is not positive semi-definite (a diagonal entry or "
                           "the determinant is negative)");
    }
    auto [it, inserted] = index_of_id.emplace(l.id, i);
    if (!inserted) {
      return Status::Error(Describe(i, l) + ": duplicate id, also used by landmark " +
                           std::to_string(it->second));
    }
  }
  return Status::Ok();
}

std::string EncodeLineMapFile(const LineMap& map) {
  std::string payload;
  LineMapToProto(map).SerializeToString(&payload);
  std::string bytes(kLineMapFileMagic);
  PutU32(kLineMapSchemaVersion, &bytes);
  PutU64(payload.size(), &bytes);
  PutU32(Crc32(payload), &bytes);
  bytes += payload;
  return bytes;
}

Status DecodeLineMapFile(std::string_view bytes, LineMap* map) {
  if (bytes.size() < kLineMapFileMagic.size() ||
      bytes.substr(0, kLineMapFileMagic.size()) != kLineMapFileMagic) {
    return Status::Error("not a line map file (bad magic: expected \"MRSLMAP\\n\")");
  }
  if (bytes.size() < kLineMapFileHeaderSize) {
    return Status::Error("truncated: the header needs " + std::to_string(kLineMapFileHeaderSize) +
                         " bytes, the file has " + std::to_string(bytes.size()));
  }
  const uint32_t version = static_cast<uint32_t>(GetLittleEndian(bytes, 8, 4));
  if (version != kLineMapSchemaVersion) {
    return Status::Error("wrong version: file has schema version " + std::to_string(version) +
                         ", this program reads version " + std::to_string(kLineMapSchemaVersion));
  }
  const uint64_t length = GetLittleEndian(bytes, 12, 8);
  const uint32_t crc = static_cast<uint32_t>(GetLittleEndian(bytes, 20, 4));
  const size_t available = bytes.size() - kLineMapFileHeaderSize;
  if (length > available) {
    return Status::Error("truncated: the header announces " + std::to_string(length) +
                         " payload bytes, the file has " + std::to_string(available));
  }
  if (length < available) {
    return Status::Error(std::to_string(available - length) +
                         " unexpected bytes after the map payload");
  }
  const std::string_view payload = bytes.substr(kLineMapFileHeaderSize);
  if (Crc32(payload) != crc) {
    return Status::Error("corrupt: CRC-32 of the payload does not match the header");
  }
  io::LineMapProto proto;
  if (!proto.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
    return Status::Error("corrupt: the payload is not a mrslam.io.LineMapProto");
  }
  return LineMapFromProto(proto, map);
}

Status SaveLineMapFile(const LineMap& map, const std::string& path, const MapSaveHooks& hooks) {
  Status valid = ValidateLineMap(map);
  if (!valid.ok()) return Status::Error("refusing to save " + path + ": " + valid.message());

  AtomicWriteHooks atomic;
  atomic.before_rename = hooks.before_rename;
  return WriteFileAtomically(path, EncodeLineMapFile(map), atomic);
}

Status LoadLineMapFile(const std::string& path, LineMap* map) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(ErrnoText("cannot open map file", path));
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) return Status::Error(ErrnoText("cannot read map file", path));
  Status status = DecodeLineMapFile(contents.str(), map);
  if (!status.ok()) return Status::Error(path + ": " + status.message());
  return Status::Ok();
}

}  // namespace mrslam
