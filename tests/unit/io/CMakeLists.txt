# Tests of common/io.
