#!/usr/bin/env bash
# Static consistency of docker/ (no Docker needed; deploy/compose-test.sh runs it for
# real): the compose file runs the rig's services with the rig's configs, each host with
# its Cyclone XML and that XML's address, each robot's services with its robot id, its own
# data folder and its own identity from the security policy; every file it names exists;
# the Dockerfile builds from debian:bookworm only (there is no registry) with the
# project's install script.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
compose=docker/docker-compose.yml
rig=deploy/rig/rig.sh
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }

# block SERVICE: the lines of one service of the compose file.
block() {
  awk -v s="$1" '/^services:/ { in_s = 1; next } in_s && /^[^ #]/ { in_s = 0 }
    in_s && /^  [A-Za-z0-9_-]+:/ { cur = $1; sub(":", "", cur) } in_s && cur == s' "$compose"
}
services=$(awk '/^services:/ { s = 1; next } s && /^[^ #]/ { s = 0 }
  s && /^  [A-Za-z0-9_-]+:/ { n = $1; sub(":", "", n); print n }' "$compose")
check "compose has services" "[[ -n '$services' ]]"

# The web view (services/web) is being written: its files are checked once it is there.
for f in $(grep -v '^ *#' "$compose" | grep -o 'deploy/[A-Za-z0-9_./-]*' | sort -u); do
  if [[ ! -e $f && ! -d services/web ]] && [[ $(block basestation-web | grep -c "$f") -gt 0 ]] &&
     [[ $(grep -c "$f" "$compose") -eq $(block basestation-web | grep -c "$f") ]]; then
    echo "skip: $f (named by the web view only; services/web is not in this tree yet)"
    continue
  fi
  check "$f exists" "[[ -e $f ]]"
done

# Hosts: name, Cyclone XML, the service whose network the others of that host share.
declare -A xml=([wheelchair1]=wheelchair [wheelchair2]=wheelchair2 [basestation]=basestation)
declare -A first=([wheelchair1]=wheelchair1-line-extractor [wheelchair2]=wheelchair2-line-extractor
                  [basestation]=basestation-map-server-wheelchair1)
for host in wheelchair1 wheelchair2 basestation; do
  address=$(grep -o 'NetworkInterface address="[0-9.]*"' "deploy/cyclonedds/${xml[$host]}.xml" | grep -o '[0-9.]*')
  check "$host: deploy/cyclonedds/${xml[$host]}.xml has an address ($address)" "[[ -n '$address' ]]"
  check "$host: compose gives ${first[$host]} that address" \
    "block ${first[$host]} | grep -q 'ipv4_address: $address'"
  n=0
  for s in $(grep "^$host-" <<<"$services"); do
    n=$((n + 1))
    check "$s: Cyclone config deploy/cyclonedds/${xml[$host]}.xml" \
      "block $s | grep -q 'dds.cyclone_config=file://deploy/cyclonedds/${xml[$host]}.xml\$'"
    [[ $s == "${first[$host]}" ]] ||
      check "$s: shares the network of ${first[$host]}" \
        "block $s | grep -q 'network_mode: \"service:${first[$host]}\"'"
    check "$s: the volume of $host and the keystore read-only" \
      "block $s | grep -q '<<: \\*$host\$' && grep -A4 '^x-$host:' $compose | grep -q -- '- ./keystore:/keystore:ro'"
  done
  check "$host: compose runs $n services there" "[[ $n -ge 3 ]]"
done
# The netns rig's addresses of the one-robot hosts (its second wheelchair comes with --robots 2).
for a in 10.250.0.2 10.250.0.3; do
  check "the rig gives a host $a" "grep -q 'addr add $a/29' $rig"
done

for s in $services; do
  bin=$(block "$s" | grep -o 'mrslam-[a-z-]*' | grep -v '^mrslam-data' | head -1)
  host=${s%%-*}
  robot=$host
  [[ $host == basestation ]] && robot=${s##*-}
  [[ $bin == mrslam-web ]] && robot=""
  if [[ $bin != mrslam-web ]]; then
    rig_config=$(grep -A4 "$bin)" "$rig" | grep -o 'deploy/config/[a-z_]*\.pbtxt' | head -1)
    check "$s: $bin with the rig's config (${rig_config:-none})" \
      "[[ -n '$rig_config' ]] && block $s | grep -q -- '--config $rig_config'"
  fi
  enclave=$(deploy/security/enclave.sh /keystore "$bin" "$host" 2>/dev/null)
  check "$s: DDS Security as ${enclave#/keystore/enclaves/} (policy.txt runs it there)" \
    "[[ -n '$enclave' ]] && block $s | grep -q -- '--set dds.security.enclave=$enclave\$'"
  if [[ -n $robot ]]; then
    check "$s: robot id $robot" "block $s | grep -q -- '--set dds.robot_id=$robot\$'"
    check "$s: writes under /data/$robot/ only" \
      "! block $s | grep -o '/data/[A-Za-z0-9_]*' | grep -qv '^/data/$robot\$'"
  fi
done
check "wheelchair2 replays another world than wheelchair1" \
  "block wheelchair2-acquisition | grep -q -- '--set scenario=' && ! block wheelchair1-acquisition | grep -q -- '--set scenario='"
check "compose uses the rig's subnet 10.250.0.0/29" "grep -q 'subnet: 10.250.0.0/29' $compose"
check "every FROM of the Dockerfile is debian:bookworm (there is no registry)" \
  "[[ \$(grep -c '^FROM ' docker/Dockerfile) -ge 2 && -z \$(grep '^FROM ' docker/Dockerfile | grep -v '^FROM debian:bookworm ') ]]"
check "Dockerfile installs with deploy/install-deps.sh" "grep -q 'RUN /src/deploy/install-deps.sh' docker/Dockerfile"
check ".dockerignore keeps .git, the build folders and the keystore out of the image's context" \
  "grep -qx '.git' .dockerignore && grep -qx 'build' .dockerignore && grep -qx '\*\*/keystore' .dockerignore"
exit $fail
