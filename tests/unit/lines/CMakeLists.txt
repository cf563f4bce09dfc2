# Tests of common/lines.
