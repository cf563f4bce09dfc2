# Tests of common/sim.
