# One folder per module of common/, tests named after what they test.
add_subdirectory(time)
add_subdirectory(geometry)
add_subdirectory(config)
add_subdirectory(logging)
add_subdirectory(dds)
