#!/usr/bin/env bash
# tools/format-check.sh in a scratch repository: old badly laid-out code passes untouched,
# a badly laid-out changed line fails naming its file, --fix mends it, and on main the
# last commit is what is checked. Usage: format-check-test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=$1
work=$2/format-check-repo
rm -rf "$work"
mkdir -p "$work/tools"
cp "$src/tools/format-check.sh" "$work/tools/"
cp "$src/.clang-format" "$work/"
cd "$work"
git() { command git -c user.name=test -c user.email=test@example.invalid "$@"; }
git init -q -b main
fail() { echo "FAILED: $*"; exit 1; }

# Old code that does not follow .clang-format (a 120-column line, odd spacing).
cat > old.cpp <<'EOF'
int   oddlySpaced( int x ){ return x+1; }
int aVeryLongFunctionNameThatGoesOnAndOn(int first, int second, int third, int fourth, int fifth, int sixth) { return 0; }
EOF
git add -A && git commit -q -m base

git checkout -q -b topic
printf 'int added(int x) { return x; }\n' >> old.cpp
git commit -q -am "a well laid-out line next to old code"
./tools/format-check.sh || fail "old code around a good change was checked"

printf 'int   badlyAdded( int x ){ return x; }\n' > new.cpp
git add new.cpp
if out=$(./tools/format-check.sh 2>&1); then fail "a badly laid-out new line passed"; fi
grep -q "new.cpp" <<<"$out" || fail "the report does not name new.cpp: $out"
grep -q "old.cpp" <<<"$out" && fail "the report names untouched old.cpp: $out"

./tools/format-check.sh --fix >/dev/null
grep -qx 'int badlyAdded(int x) { return x; }' new.cpp || fail "--fix did not mend new.cpp: $(cat new.cpp)"
./tools/format-check.sh >/dev/null || fail "still failing after --fix"
grep -q "oddlySpaced( int x )" old.cpp || fail "--fix touched old code"

# On main: the last commit is checked (a landing), not the whole history.
git commit -q -m "formatted" new.cpp
git checkout -q main
git merge -q --no-ff -m "land topic" topic
./tools/format-check.sh >/dev/null || fail "a clean landing failed on main"
printf 'int   earlier( ){return 1;}\n' >> new.cpp
git commit -q -am "a bad line landed before the check existed"
printf 'int later() { return 2; }\n' >> new.cpp
git commit -q -am "a good last commit"
./tools/format-check.sh >/dev/null || fail "on main, commits before the last were checked"
printf 'int   worse( ){return 1;}\n' >> new.cpp
git commit -q -am "a bad line on main"
if ./tools/format-check.sh >/dev/null 2>&1; then fail "a bad last commit on main passed"; fi
[ "$(./tools/format-check.sh --base HEAD >/dev/null 2>&1; echo $?)" = 0 ] \
  || fail "--base HEAD (no change) did not pass"
[ "$(./tools/format-check.sh --base nonsense >/dev/null 2>&1; echo $?)" = 2 ] \
  || fail "an unknown base is not a usage error"
echo "format-check: checks changed lines only"
