# Tests of common/holds.
