#!/usr/bin/env bash
# Fails, naming the files, when a C++ file is not formatted as .clang-format says
# (scripts/format.sh fixes it). Run by `make test` as the ctest test FormatCheck.
set -uo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang-format >/dev/null; then
  echo "check-format: clang-format is not installed (scripts/install-deps.sh installs it)" >&2
  exit 1
fi
mapfile -d '' files < <(git ls-files --cached --others --exclude-standard -z '*.cpp' '*.hpp' '*.h')
if [ ${#files[@]} -eq 0 ]; then
  echo "check-format: no C++ files found (is this a git checkout?)" >&2
  exit 1
fi
if ! clang-format --dry-run -Werror "${files[@]}" 2>/tmp/check-format.$$; then
  grep -o '^[^:]*:[0-9]*:[0-9]*: error' /tmp/check-format.$$ | cut -d: -f1 | sort -u | sed 's/^/not formatted: /'
  rm -f /tmp/check-format.$$
  echo "check-format: run scripts/format.sh" >&2
  exit 1
fi
rm -f /tmp/check-format.$$
echo "check-format: ${#files[@]} files formatted"
