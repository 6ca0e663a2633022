#!/usr/bin/env bash
# Checks or applies .clang-format over the project's C++ files (those tracked by git).
#   scripts/format.sh --check   list the files that differ, exit 1 if any (changes nothing)
#   scripts/format.sh --fix     rewrite them in place
# Needs clang-format (Debian package clang-format, in scripts/install-deps.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-}"
case "$mode" in
  --check | --fix) ;;
  *)
    echo "usage: scripts/format.sh --check | --fix" >&2
    exit 2
    ;;
esac
command -v clang-format >/dev/null || { echo "format.sh: clang-format not found (apt-get install clang-format)" >&2; exit 2; }
mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.h' '*.cc')
if [ "$mode" = --fix ]; then
  clang-format -i --style=file "${files[@]}"
  echo "format.sh: formatted ${#files[@]} files"
  exit 0
fi
bad=0
lines=0
for f in "${files[@]}"; do
  n=$(clang-format --style=file "$f" | diff "$f" - | grep -c '^[<>]' || true)
  if [ "$n" -gt 0 ]; then
    echo "$f: $n lines differ"
    bad=$((bad + 1))
    lines=$((lines + n))
  fi
done
if [ "$bad" -gt 0 ]; then
  echo "format.sh: $bad of ${#files[@]} files differ from .clang-format ($lines diff lines); run scripts/format.sh --fix" >&2
  exit 1
fi
echo "format.sh: all ${#files[@]} files follow .clang-format"
