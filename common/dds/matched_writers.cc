#include "common/dds/matched_writers.h"

#include <algorithm>
#include <cstring>

namespace mrslam::dds {

std::vector<dds_instance_handle_t> MatchedWriters(dds_entity_t reader) {
  std::vector<dds_instance_handle_t> handles(16);
  for (;;) {
    const dds_return_t n = dds_get_matched_publications(reader, handles.data(), handles.size());
    if (n < 0) return {};
    // The count of all matched writers, of which at most handles.size() were filled in.
    if (static_cast<size_t>(n) <= handles.size()) {
      handles.resize(static_cast<size_t>(n));
      return handles;
    }
    handles.resize(static_cast<size_t>(n));
  }
}

bool IsMatchedWriter(dds_entity_t reader, dds_instance_handle_t writer) {
  const std::vector<dds_instance_handle_t> matched = MatchedWriters(reader);
  return std::find(matched.begin(), matched.end(), writer) != matched.end();
}

std::optional<WriterGuid> MatchedWriterGuid(dds_entity_t reader, dds_instance_handle_t writer) {
  dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader, writer);
  if (endpoint == nullptr) return std::nullopt;
  WriterGuid guid;
  std::memcpy(guid.data(), endpoint->key.v, guid.size());
  dds_builtintopic_free_endpoint(endpoint);
  return guid;
}

}  // namespace mrslam::dds
