#!/usr/bin/env bash
# Installs the Debian 12 packages MAVI needs, and only those that are missing, then the browser
# tests' npm packages (tests/browser: playwright-core, pinned by its package-lock.json) when they
# are not installed as locked. Idempotent: a second run does nothing but check. Needs root (or
# sudo) for the Debian part.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake make pkg-config ccache clang-format git
  clang libclang-rt-14-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libyaml-cpp-dev libeigen3-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  libturbojpeg0-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libompl-dev
  liburdfdom-dev libcli11-dev
  libboost-dev nlohmann-json3-dev
  chromium nodejs  # the browser tests (tests/browser): Debian's Chromium, driven by playwright-core on node
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

# npm: Debian's package where no npm came with the machine's Node.js (NodeSource's brings its own,
# and Debian's npm would not install beside it).
if ! command -v npm >/dev/null 2>&1; then
  missing+=(npm)
fi

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then
    sudo_cmd=(sudo)
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The browser tests' packages, exactly as locked (npm ci), unless the lock installed last time is
# this one.
lock=tests/browser/package-lock.json
stamp=tests/browser/node_modules/.mavi-installed-lock
if ! cmp -s "$lock" "$stamp" 2>/dev/null; then
  echo "install-deps: npm ci in tests/browser"
  (cd tests/browser && npm ci --no-audit --no-fund --loglevel=error)
  cp "$lock" "$stamp"
fi
