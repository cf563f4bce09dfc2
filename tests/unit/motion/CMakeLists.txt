# Tests of common/motion.
