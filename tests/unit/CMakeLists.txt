# One folder per module of common/, tests named after what they test.
foreach(module time geometry config logging health io lines pose holds motion fusion sim slam estimator eval plot dds)
  add_subdirectory(${module})
endforeach()
