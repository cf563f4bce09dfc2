#!/usr/bin/env bash
# The enclave of a service in a keystore made by make-keystore.sh, its host taken from
# policy.txt (the first host of the service's row), so that the scripts that start the
# services do not each keep their own copy of who runs where. HOST picks another of the
# row's hosts (the two-robot rig's wheelchair2).
#   deploy/security/enclave.sh KEYSTORE mrslam-line-extractor [HOST]
#   -> KEYSTORE/enclaves/wheelchair/line_extractor
set -euo pipefail
[[ $# -eq 2 || $# -eq 3 ]] || { echo "usage: enclave.sh KEYSTORE SERVICE [HOST]" >&2; exit 2; }
identity=${2#mrslam-}
identity=${identity//-/_}
host=$(awk -v id="$identity" '$1 == id { split($2, h, ","); print h[1]; exit }' \
  "$(dirname "$0")/policy.txt")
[[ -n $host ]] || { echo "enclave.sh: $identity is not in policy.txt" >&2; exit 2; }
if [[ $# -eq 3 ]]; then
  awk -v id="$identity" -v host="$3" '$1 == id { n = split($2, h, ","); for (i = 1; i <= n; ++i)
    if (h[i] == host || h[i] == "any") found = 1 } END { exit !found }' \
    "$(dirname "$0")/policy.txt" ||
    { echo "enclave.sh: policy.txt does not run $identity on $3" >&2; exit 2; }
  host=$3
fi
echo "$1/enclaves/$host/$identity"
