# Sourced by the evaluation scripts (live_eval.sh, eval-suite.sh, multirate-study.sh,
# protocol.sh), from the repository root: what they all do the same way.

# Installs the packages and builds the tools and services the evaluations run.
build_eval_binaries() {
  deploy/install-deps.sh
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build build -j"$(nproc)" --target mrslam mrslam-acquisition mrslam-line-extractor \
    mrslam-estimator >/dev/null
}

# The ATE (RMSE, m) of trajectory $1 against the ground truth $2, empty if none; $bin holds
# the binaries.
ate_of() {
  "$bin/mrslam" eval --trajectory "$1" --truth "$2" 2>/dev/null | awk '$1 == "ate_rmse_m" { print $2 }'
}

# The relations error (translation, m) of trajectory $1 against the relations file $2, empty
# if none; further arguments go to `mrslam eval` (log_eval_args).
relations_of() {
  "$bin/mrslam" eval --trajectory "$1" --relations "$2" "${@:3}" 2>/dev/null |
    awk '$1 == "translation_m" { print $2 }'
}

# The `mrslam eval` arguments public log $1 needs, one per line: fr079's relations are in the
# frame of its laser, 0.04 m ahead of the robot's centre (README, the relations row), the
# others' in the robot's. One place, so that every evaluation scores a log the same way.
log_eval_args() {
  if [[ $1 == fr079 ]]; then printf '%s\n' --sensor-mount 0.04 0 0; fi
}
