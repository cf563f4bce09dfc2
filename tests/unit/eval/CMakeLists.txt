# Tests of common/eval.
