#!/usr/bin/env bash
# Offline test of tools/fetch-cwru.sh: a file:// "server" with one good and one altered record.
set -euo pipefail
script=${1:?usage: fetch_cwru_test.sh path/to/fetch-cwru.sh}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/server"
printf 'first record\n' > "$work/server/118.mat"
printf 'second record\n' > "$work/server/119.mat"
printf 'whole normal record\n' > "$work/server/97.mat"
good=$(sha256sum "$work/server/118.mat" | cut -d' ' -f1)
wrong=$(printf 'what the manifest expected\n' | sha256sum | cut -d' ' -f1)
{
  printf 'location\tfile\tcwru_number\tsha256\n'  # columns in another order than the shared one
  printf 'ball\tB007_0_118.mat\t118\t%s\n' "$good"
  printf 'ball\tB007_1_119.mat\t119\t%s\n' "$wrong"
  printf 'normal\tNormal_0_97_part1.mat\t97\t%s\n' "$good"
} > "$work/MANIFEST.tsv"

fail() { echo "FAIL: $*" >&2; exit 1; }

set +e
CWRU_BASE_URL="file://$work/server" "$script" "$work/dest" "$work/MANIFEST.tsv" \
  > "$work/out" 2> "$work/err"
rc=$?
set -e
cat "$work/out" "$work/err"
[[ $rc == 1 ]] || fail "exit status $rc, expected 1 for a checksum mismatch"
cmp -s "$work/server/118.mat" "$work/dest/B007_0_118.mat" || fail "good file not in place"
[[ ! -e $work/dest/B007_1_119.mat ]] || fail "mismatched file installed under its name"
[[ -f $work/dest/B007_1_119.mat.sha256-mismatch ]] || fail "mismatched download not kept"
grep -q "MISMATCH B007_1_119.mat" "$work/err" || fail "no mismatch message"
grep -q "$wrong" "$work/err" || fail "mismatch message lacks the expected checksum"
cmp -s "$work/server/97.mat" "$work/dest/Normal_0_97.mat" || fail "whole record of a part"
grep -q "UNVERIFIED Normal_0_97_part1.mat" "$work/err" || fail "no note about the part file"
cmp -s "$work/MANIFEST.tsv" "$work/dest/MANIFEST.tsv" || fail "manifest not copied"
[[ -z $(find "$work/dest" -name '.fetch.*') ]] || fail "temporary download left behind"

# Second run: the good file is kept, not downloaded again (the server copy is gone).
rm "$work/server/118.mat"
set +e
CWRU_BASE_URL="file://$work/server" "$script" "$work/dest" "$work/MANIFEST.tsv" \
  > "$work/out" 2> "$work/err"
set -e
grep -q "ok       B007_0_118.mat (already present)" "$work/out" || fail "present file not kept"

# A manifest without the needed columns is refused with status 2.
printf 'file\tsha256\nx.mat\t%s\n' "$good" > "$work/bad.tsv"
set +e
"$script" "$work/dest2" "$work/bad.tsv" 2> "$work/err"
rc=$?
set -e
[[ $rc == 2 ]] || fail "bad manifest gave status $rc, expected 2"
grep -q "lacks file, cwru_number or sha256" "$work/err" || fail "no message for bad manifest"
echo "fetch-cwru test passed"
