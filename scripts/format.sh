#!/usr/bin/env bash
# Applies .clang-format to every C++ file git knows of (and to new ones not yet added).
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files --cached --others --exclude-standard -z '*.cpp' '*.hpp' '*.h' | xargs -0 -r clang-format -i
