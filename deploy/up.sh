#!/usr/bin/env bash
# The main job: the services on the simulated wheelchair, leaving a map, a trajectory and
# a picture. Not available yet: the services come with issue #7.
echo "deploy/up.sh: the services (acquisition, line extractor, estimator, map server," >&2
echo "recorder) are not built yet (issue #7); nothing to run. Use deploy/test.sh." >&2
exit 1
