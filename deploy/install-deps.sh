#!/usr/bin/env bash
# Installs every Debian package mrslam needs to build, test and run. Idempotent: quiet
# and fast (one dpkg query) when everything is present; installs only what is missing.
# Usage: deploy/install-deps.sh [--tests] [--print]
#   --tests  also what only the tests need: Debian's chromium, Node.js with npm and curl
#            (the live view's browser test drives chromium with npm's puppeteer-core)
#   --print  lists the packages and exits
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config
  # DDS: idlc is in cyclonedds-tools, which cyclonedds-dev only recommends
  cyclonedds-dev cyclonedds-tools
  # maths, configuration and file formats, logging, command lines
  libeigen3-dev libprotobuf-dev protobuf-compiler libspdlog-dev libcli11-dev zlib1g-dev
  # the live view (mrslam-web): HTTP server, JSON
  libcpp-httplib-dev nlohmann-json3-dev
  # DDS Security: certificates' dates read by the services, the keystore made by openssl
  libssl-dev openssl
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # network namespaces for the two-host rig; /usr/bin/time for peak-memory figures
  iproute2 time
)

print=0
for arg in "$@"; do
  case "$arg" in
    --tests)
      PACKAGES+=(chromium nodejs curl)
      # Debian's nodejs comes without npm; other builds of it (NodeSource) bring their own.
      command -v npm >/dev/null || PACKAGES+=(npm) ;;
    --print) print=1 ;;
    *) echo "install-deps: unknown argument $arg" >&2; exit 2 ;;
  esac
done
if [[ $print -eq 1 ]]; then
  printf '%s\n' "${PACKAGES[@]}"
  exit 0
fi

missing=()
# One dpkg query for all; a package dpkg has never heard of prints no line, so compare
# against the list rather than trusting the output alone.
installed=" $(dpkg-query -W -f='${Package}:${db:Status-Status} ' "${PACKAGES[@]}" 2>/dev/null || true) "
for p in "${PACKAGES[@]}"; do
  [[ "$installed" == *" $p:installed "* ]] || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
# Refresh the package lists only when they are missing or older than a day.
if [[ -z "$(find /var/lib/apt/lists -maxdepth 1 -name '*Packages*' -mmin -1440 2>/dev/null | head -1)" ]]; then
  $SUDO apt-get update -qq
fi
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done" >&2
