# Tests of common/slam.
