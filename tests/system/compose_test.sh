#!/usr/bin/env bash
# There is no Docker engine on these machines, so docker/ is checked for what can be
# checked without one: the compose file uses the rig's commands, configs, Cyclone XML and
# subnet, every file it names exists, and the Dockerfile builds on bookworm with the
# project's install script.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
compose=docker/docker-compose.yml
rig=deploy/rig/rig.sh
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }

for f in $(grep -o 'deploy/[A-Za-z0-9_./-]*' "$compose" | sort -u); do
  check "$f exists" "[[ -e $f ]]"
done
for service in mrslam-acquisition mrslam-line-extractor mrslam-estimator mrslam-map-server mrslam-recorder; do
  rig_config=$(grep -A1 "$service" "$rig" | grep -o 'deploy/config/[a-z_]*\.pbtxt' | head -1)
  compose_config=$(grep -A2 "^ *$service " "$compose" | grep -o 'deploy/config/[a-z_]*\.pbtxt' | head -1)
  check "$service: same config in the rig and compose ($rig_config)" \
    "[[ -n '$rig_config' && '$rig_config' == '$compose_config' ]]"
done
for host in wheelchair basestation; do
  address=$(grep -o 'NetworkInterface address="[0-9.]*"' "deploy/cyclonedds/$host.xml" | grep -o '[0-9.]*')
  ipv4=$(grep -B3 "cyclonedds/$host.xml" "$compose" | grep -o 'ipv4_address: [0-9.]*' | head -1)
  uses=$(grep -c "cyclonedds/$host.xml" "$compose")
  check "$host: compose runs $uses service(s) with deploy/cyclonedds/$host.xml" "[[ $uses -ge 2 ]]"
  check "$host: the rig gives it $address" "grep -q 'addr add $address/29' $rig"
  check "$host: compose gives it $address" "grep -q 'ipv4_address: $address' $compose"
done
for service in mrslam-acquisition mrslam-line-extractor mrslam-estimator mrslam-map-server mrslam-recorder; do
  enclave=$(grep -A4 "^ *$service " "$compose" | grep -o 'dds.security.enclave=/keystore/enclaves/[a-z_]*/[a-z_]*' | head -1)
  identity=${enclave##*/}
  check "$service: DDS Security with its own identity (${identity:-none})" \
    "[[ -n '$identity' && '$identity' == \$(echo ${service#mrslam-} | tr - _) ]] && grep -q '^$identity ' deploy/security/policy.txt"
done
check "compose mounts the keystore read-only" "grep -q -- '- ./keystore:/keystore:ro' $compose"
check "compose uses the rig's subnet 10.250.0.0/29" "grep -q 'subnet: 10.250.0.0/29' $compose"
check "Dockerfile is multi-stage on bookworm" "[[ \$(grep -c '^FROM debian:bookworm' docker/Dockerfile) -ge 2 ]]"
check "Dockerfile installs with deploy/install-deps.sh" "grep -q 'RUN /src/deploy/install-deps.sh' docker/Dockerfile"
check ".dockerignore keeps .git and the build folders out of the image's context" \
  "grep -qx '.git' .dockerignore && grep -qx 'build' .dockerignore"
exit $fail
