# Tests of common/fusion.
