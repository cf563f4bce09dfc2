# Tests of common/pose.
