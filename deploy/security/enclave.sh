#!/usr/bin/env bash
# The enclave of a service in a keystore made by make-keystore.sh, its host taken from
# policy.txt (the first host of the service's row), so that the scripts that start the
# services do not each keep their own copy of who runs where.
#   deploy/security/enclave.sh KEYSTORE mrslam-line-extractor
#   -> KEYSTORE/enclaves/wheelchair/line_extractor
set -euo pipefail
[[ $# -eq 2 ]] || { echo "usage: enclave.sh KEYSTORE SERVICE" >&2; exit 2; }
identity=${2#mrslam-}
identity=${identity//-/_}
host=$(awk -v id="$identity" '$1 == id { split($2, h, ","); print h[1]; exit }' \
  "$(dirname "$0")/policy.txt")
[[ -n $host ]] || { echo "enclave.sh: $identity is not in policy.txt" >&2; exit 2; }
echo "$1/enclaves/$host/$identity"
