// mrslam-line-extractor: mrslam/scan in, mrslam/lines out (services/line_extractor/).
#include "services/common/run_service.h"
#include "services/line_extractor/line_extractor_service.h"

int main(int argc, char** argv) {
  return mrslam::RunService<mrslam::LineExtractorService, mrslam::LineExtractorServiceOptions>(
      "mrslam-line-extractor", "Extracts lines from laser scans (DDS mrslam/scan -> mrslam/lines)",
      argc, argv);
}
