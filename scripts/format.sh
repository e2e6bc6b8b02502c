#!/usr/bin/env bash
# Applies .clang-format (VTK's style) to the repository's C++ sources, in place.
#   scripts/format.sh            format every tracked C++ file (git ls-files: no build folders)
#   scripts/format.sh --check    change nothing; list the files that would change, exit 1 if any
#   scripts/format.sh FILE...    format only these files
# Needs clang-format (Debian: apt-get install clang-format, or scripts/setup.sh format).
# CI does not run it: formatting is a contributor's step, not a test.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
if ! command -v clang-format >/dev/null 2>&1; then
  echo "format.sh: clang-format not found (apt-get install clang-format, or scripts/setup.sh format)" >&2
  exit 2
fi
check=0
if [ "${1:-}" = "--check" ]; then
  check=1
  shift
fi
if (($#)); then
  files=("$@")
else
  mapfile -t files < <(git ls-files -- '*.h' '*.hxx' '*.txx' '*.cxx' '*.cpp' '*.cc')
fi
((${#files[@]})) || exit 0
if ((check)); then
  changed=0
  for f in "${files[@]}"; do
    if ! clang-format --style=file "$f" | cmp -s - "$f"; then
      echo "$f"
      changed=1
    fi
  done
  exit "$changed"
fi
clang-format --style=file -i "${files[@]}"
