#ifndef MRSLAM_COMMON_IO_MAP_FILE_H_
#define MRSLAM_COMMON_IO_MAP_FILE_H_

// Line map files: a LineMap (common/map/line_map.h) as Protobuf (common/io/line_map.proto)
// behind a small binary header, saved atomically and validated on load.
//
// File layout (all integers little endian):
//   bytes  0..7   magic "MRSLMAP\n"
//   bytes  8..11  schema version (kLineMapSchemaVersion)
//   bytes 12..19  payload length N
//   bytes 20..23  CRC-32 (zlib) of the payload
//   bytes 24..    N bytes: a serialized mrslam.io.LineMapProto
// The CRC and the length tell a truncated or damaged file from a valid one before a
// single landmark is trusted.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "common/io/line_map.pb.h"
#include "common/map/line_map.h"
#include "common/status/status.h"

namespace mrslam {

inline constexpr uint32_t kLineMapSchemaVersion = 1;
inline constexpr std::string_view kLineMapFileMagic{"MRSLMAP\n", 8};
inline constexpr size_t kLineMapFileHeaderSize = 24;

// Conversions at the edge. LineMapFromProto validates (see ValidateLineMap) and leaves
// `map` untouched on error.
io::LineMapProto LineMapToProto(const LineMap& map);
Status LineMapFromProto(const io::LineMapProto& proto, LineMap* map);

// Checks what a map file must hold: finite values, canonical lines (rho >= 0, theta in
// (-pi, pi]), symmetric positive semi-definite covariances, existence in [0, 1], unique
// ids, a frame name. The message names the landmark (index and id) and the problem.
Status ValidateLineMap(const LineMap& map);

// The whole file as bytes, and back. Decode names the problem: bad magic, wrong version,
// truncated, CRC mismatch, unparsable payload, or what ValidateLineMap found.
std::string EncodeLineMapFile(const LineMap& map);
Status DecodeLineMapFile(std::string_view bytes, LineMap* map);

// Test seam: called after the temporary file is written and synced, before it is renamed
// over the target. An error aborts the save there (as a crash would).
struct MapSaveHooks {
  std::function<Status()> before_rename;
};

// Saves atomically: writes a temporary file in the same folder, fsyncs it, renames it over
// `path` and fsyncs the folder, so `path` always holds either the old map or the new one,
// whatever happens mid-way. Refuses a map that ValidateLineMap rejects. On failure the
// temporary file is removed (a crash can leave a ".<name>.tmp.*" file behind; it is never
// read).
Status SaveLineMapFile(const LineMap& map, const std::string& path, const MapSaveHooks& hooks = {});

// Loads and validates; messages start with the path. `map` is untouched on error.
Status LoadLineMapFile(const std::string& path, LineMap* map);

}  // namespace mrslam

#endif  // MRSLAM_COMMON_IO_MAP_FILE_H_
