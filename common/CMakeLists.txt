# Pure libraries (no DDS, no I/O in the algorithms), one folder a module, each its own
# target mrslam::<module>. common/io holds the file formats; common/dds is the only
# library that talks to Cyclone DDS.
set(MRSLAM_COMMON_MODULES
  time status check geometry sensor map health config logging
  io lines pose holds motion fusion sim slam eval plot
  estimator dds)
foreach(module ${MRSLAM_COMMON_MODULES})
  add_subdirectory(${module})
endforeach()
