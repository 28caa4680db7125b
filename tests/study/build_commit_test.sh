#!/usr/bin/env bash
# The build's commit (Origin::commit: compare.json's origin, sweep.csv) is read at every
# build, not at configure time. On repositories of its own, cmake/build_commit.cmake follows
# new commits with no reconfigure, leaves its output untouched (nothing recompiles) when
# nothing changed, marks changed tracked files "-dirty-<hash of the diff>" (two edits, two
# hashes; an untracked file is no change), and says "unknown (not a git checkout)" outside
# one. Then the built program's sweep.csv names the commit the script reads from the source
# tree now: the library was built from the tree as it is.
#   build_commit_test.sh SCRIPT PROGRAM SOURCE_DIR
set -euo pipefail
script=$1 program=$2 source=$3
work=$(mktemp -d)  # outside every git checkout (the build folder is inside one)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
commit_of() {  # commit_of DIR OUTPUT: the commit the script writes into OUTPUT for DIR
  cmake -DSOURCE_DIR="$1" -DOUTPUT="$2" -P "$script"
  sed -n 's/.*return "\(.*\)";.*/\1/p' "$2"
}
git_in() { git -C "$repo" -c user.name=test -c user.email=test@example.invalid "$@"; }

repo=$work/repo
mkdir -p "$repo"
git_in init -q
echo one > "$repo/file.txt"
git_in add file.txt
git_in commit -q -m one
out=$work/build_commit.cpp
first=$(commit_of "$repo" "$out")
[ "$first" = "$(git_in rev-parse HEAD)" ] || fail "after one commit: '$first', HEAD is $(git_in rev-parse HEAD)"

touch -d '2000-01-01 00:00:00' "$out"
[ "$(commit_of "$repo" "$out")" = "$first" ] || fail "nothing changed, yet the commit did"
[ "$(stat -c %Y "$out")" = "$(date -d '2000-01-01 00:00:00' +%s)" ] || fail "an unchanged commit rewrote $out"

echo two > "$repo/file.txt"
dirty=$(commit_of "$repo" "$out")
[[ "$dirty" =~ ^$first-dirty-[0-9a-f]{8}$ ]] || fail "a changed tracked file: '$dirty', expected $first-dirty-XXXXXXXX"
echo three > "$repo/file.txt"
other=$(commit_of "$repo" "$out")
[[ "$other" =~ ^$first-dirty-[0-9a-f]{8}$ && "$other" != "$dirty" ]] || fail "another edit: '$other' (first edit '$dirty')"

git_in commit -q -a -m three
echo new > "$repo/untracked.txt"
second=$(commit_of "$repo" "$out")
[ "$second" = "$(git_in rev-parse HEAD)" ] && [ "$second" != "$first" ] ||
  fail "after a second commit (and an untracked file): '$second', HEAD is $(git_in rev-parse HEAD), the first $first"

mkdir -p "$work/plain"
[ "$(commit_of "$work/plain" "$out")" = "unknown (not a git checkout)" ] || fail "outside git: '$(sed -n 5p "$out")'"

# The program as built: one run, its sweep.csv's commit.
expected=$(commit_of "$source" "$work/source_commit.cpp")
"$program" compare --solvers active_set --weightings paper --representations quaternion --seeds 1 --jobs 1 -q \
  --out "$work/sweep" > /dev/null
recorded=$(sed -n 's/^commit,//p' "$work/sweep/sweep.csv")
[ "$recorded" = "$expected" ] ||
  fail "the program records commit '$recorded', the source tree is at '$expected' (built before the last commit or edit?)"
grep -qF "\"commit\": \"$expected\"" "$work/sweep/compare.json" || fail "compare.json's origin does not name $expected"
echo "build commit: $first -> $dirty -> $other -> $second; the program's: $recorded"
