#!/usr/bin/env bash
# Installs the Debian 12 packages MAVI needs, and only those that are missing.
# Idempotent: a second run does nothing but check. Needs root (or sudo).
set -euo pipefail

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
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
