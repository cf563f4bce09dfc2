# Tests of common/plot.
