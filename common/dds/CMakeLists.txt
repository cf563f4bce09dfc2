# The only library that talks to Cyclone DDS: RAII entities, QoS profiles, the waitset
# reactor and the IDL <-> core conversions. Nothing else includes dds/dds.h.
mrslam_add_library(dds
  SOURCES
    conversions.h conversions.cc
    dds_error.h dds_error.cc
    entity.h
    idl_traits.h
    matched_writers.h matched_writers.cc
    matched_readers.h matched_readers.cc
    participant.h participant.cc
    qos_profiles.h qos_profiles.cc
    reactor.h reactor.cc
    security.h security.cc
    typed_entities.h
  PROTOS dds_options.proto
  DEPS mrslam::idl CycloneDDS::ddsc mrslam::sensor mrslam::map mrslam::health mrslam::status
    mrslam::time mrslam::config
  PRIVATE_DEPS OpenSSL::Crypto)
target_compile_definitions(mrslam_dds PRIVATE
  MRSLAM_DDS_SECURITY_PLUGIN_DIR="${MRSLAM_DDS_SECURITY_PLUGIN_DIR}")
