#ifndef MRSLAM_COMMON_DDS_MATCHED_WRITERS_H_
#define MRSLAM_COMMON_DDS_MATCHED_WRITERS_H_

// Which writers a reader is matched with, and who they are: for a service that takes an
// input from one writer only (the map server's estimator, the chosen one of two odometry
// sources) and must notice when that writer is gone.

#include <dds/dds.h>

#include <array>
#include <optional>
#include <vector>

namespace mrslam::dds {

using WriterGuid = std::array<unsigned char, 16>;

// The instance handles (as in dds_sample_info_t::publication_handle) of the writers
// `reader` is matched with now; empty on error.
std::vector<dds_instance_handle_t> MatchedWriters(dds_entity_t reader);

// Whether `writer` is among them.
bool IsMatchedWriter(dds_entity_t reader, dds_instance_handle_t writer);

// The GUID of the matched writer `writer`; empty if it is no longer matched.
std::optional<WriterGuid> MatchedWriterGuid(dds_entity_t reader, dds_instance_handle_t writer);

}  // namespace mrslam::dds

#endif  // MRSLAM_COMMON_DDS_MATCHED_WRITERS_H_
