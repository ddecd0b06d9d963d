#!/usr/bin/env bash
# Checks the layout (.clang-format) of the C++ lines a change touches, never of old code
# around them: the lines that differ between a base commit and the working tree.
#
#   tools/format-check.sh               check (exit 0 clean, 1 lines to reformat, 2 usage)
#   tools/format-check.sh --fix         reformat those lines in place
#   tools/format-check.sh --base REF    compare with REF instead of the default base
#
# The default base: $SINEW_FORMAT_BASE when set; else, on a branch, where it left main
# (git merge-base HEAD main); on main itself (CI's clean clone), the last commit's first
# parent (HEAD~1), so a landing is checked for what it brought. Without such a commit
# (a first commit, a shallow clone) there is nothing to compare and the check passes.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() { sed -n '5,7s/^# \{0,1\}//p' "$0" >&2; }
fix=0
base=${SINEW_FORMAT_BASE:-}
while [ $# -gt 0 ]; do
  case "$1" in
    --fix) fix=1 ;;
    --base) [ $# -ge 2 ] || { usage; exit 2; }; base=$2; shift ;;
    --base=*) base=${1#--base=} ;;
    -h|--help) usage 2>&1; exit 0 ;;
    *) echo "format-check: unknown argument '$1'" >&2; usage; exit 2 ;;
  esac
  shift
done

# clang-format 14 is the version .clang-format is written for (Debian 12); another version
# lays some lines out differently, so prefer it by name.
formatter=$(command -v clang-format-14 || command -v clang-format || true)
differ=$(command -v clang-format-diff-14 || command -v clang-format-diff || true)
if [ -z "$formatter" ] || [ -z "$differ" ]; then
  echo "format-check: clang-format is not installed; install the Debian package clang-format" \
       "(./tools/setup.sh installs it)" >&2
  exit 2
fi

if [ -z "$base" ]; then
  if git rev-parse -q --verify main >/dev/null \
     && fork=$(git merge-base HEAD main 2>/dev/null) \
     && [ "$fork" != "$(git rev-parse HEAD)" ]; then
    base=$fork
  elif git rev-parse -q --verify HEAD~1 >/dev/null; then
    base=HEAD~1
  else
    echo "format-check: no base commit to compare with; nothing to check"
    exit 0
  fi
fi
if ! git rev-parse -q --verify "$base^{commit}" >/dev/null; then
  echo "format-check: '$base' is not a commit" >&2
  exit 2
fi

changes=$(git diff -U0 --no-color --no-ext-diff "$base" -- '*.cpp' '*.h' '*.cc' '*.hpp')
described="C++ lines changed since $(git rev-parse --short "$base")"
if [ -z "$changes" ]; then
  echo "format-check: no $described"
  exit 0
fi
if [ "$fix" = 1 ]; then
  printf '%s\n' "$changes" | "$differ" -p1 -i -binary "$formatter"
  echo "format-check: reformatted the $described"
  exit 0
fi
wanted=$(printf '%s\n' "$changes" | "$differ" -p1 -binary "$formatter")
if [ -n "$wanted" ]; then
  printf '%s\n' "$wanted"
  echo "format-check: the $described do not follow .clang-format (the diff above says how" \
       "they should read); tools/format-check.sh --fix --base $base reformats them" >&2
  exit 1
fi
echo "format-check: the $described follow .clang-format"
