#!/usr/bin/env bash
# Downloads the CWRU recordings listed in a manifest from the public CWRU Bearing Data Center,
# names them as the manifest does and verifies each file's SHA-256.
#
#   tools/fetch-cwru.sh DEST [MANIFEST]
#
# DEST      folder to fill (created if needed); MANIFEST is copied into it as MANIFEST.tsv, so
#           that BEARINGDX_CWRU_DIR=DEST works for the tests afterwards.
# MANIFEST  TSV with at least the columns file, cwru_number, sha256 (found by header name);
#           default ../shared/data/cwru/MANIFEST.tsv relative to the repository root.
# CWRU_BASE_URL overrides the download folder (default
#           https://engineering.case.edu/sites/default/files); each record is <base>/<nnn>.mat.
#           A file:// URL works too (that is how the script is tested offline).
#
# Files already in DEST with the right checksum are kept. A download whose checksum differs is
# kept as DEST/<file>.sha256-mismatch for inspection, and the script exits 1 at the end.
# Rows named *_partN.mat are pieces cut from a record by whoever made the manifest: they
# cannot be downloaded as such; the whole record is saved under the name without _partN and
# reported as unverified (exit status unaffected).
set -euo pipefail

usage() {
  sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//' >&2
  exit 2
}

[[ $# -ge 1 && $# -le 2 && $1 != -h && $1 != --help ]] || usage
dest=$1
repo_root=$(cd "$(dirname "$0")/.." && pwd)
manifest=${2:-$repo_root/../shared/data/cwru/MANIFEST.tsv}
base_url=${CWRU_BASE_URL:-https://engineering.case.edu/sites/default/files}
base_url=${base_url%/}

if [[ ! -f $manifest ]]; then
  echo "fetch-cwru: manifest '$manifest' not found (give its path as the second argument)" >&2
  exit 2
fi
command -v curl > /dev/null || { echo "fetch-cwru: curl is required" >&2; exit 2; }
if command -v sha256sum > /dev/null; then
  sha256() { sha256sum "$1" | cut -d' ' -f1; }
elif command -v shasum > /dev/null; then
  sha256() { shasum -a 256 "$1" | cut -d' ' -f1; }
else
  echo "fetch-cwru: sha256sum or shasum is required" >&2
  exit 2
fi

# file, cwru_number and sha256 of each data row, tab-separated, found by header name.
rows=$(awk -F'\t' '
  NR == 1 {
    for (i = 1; i <= NF; i++) col[$i] = i
    if (!("file" in col) || !("cwru_number" in col) || !("sha256" in col)) {
      print "manifest header lacks file, cwru_number or sha256" > "/dev/stderr"; exit 3
    }
    next
  }
  /^[[:space:]]*$/ || /^#/ { next }
  {
    if ($col["cwru_number"] !~ /^[0-9]+$/) {
      printf "manifest line %d: cwru_number \"%s\" is not a number\n", NR, $col["cwru_number"] > "/dev/stderr"
      exit 3
    }
    if ($col["sha256"] !~ /^[0-9a-f]+$/ || length($col["sha256"]) != 64) {
      printf "manifest line %d: sha256 is not 64 hex digits\n", NR > "/dev/stderr"; exit 3
    }
    if ($col["file"] == "" || $col["file"] ~ /\//) {
      printf "manifest line %d: bad file name \"%s\"\n", NR, $col["file"] > "/dev/stderr"; exit 3
    }
    print $col["file"] "\t" $col["cwru_number"] "\t" $col["sha256"]
  }' "$manifest") || { echo "fetch-cwru: cannot use manifest '$manifest'" >&2; exit 2; }

mkdir -p "$dest"
if [[ ! "$manifest" -ef "$dest/MANIFEST.tsv" ]]; then cp "$manifest" "$dest/MANIFEST.tsv"; fi
ok=0 mismatched=0 failed=0 unverified=0
tmp=""
trap 'if [[ -n $tmp ]]; then rm -f "$tmp"; fi' EXIT

while IFS=$'\t' read -r file number expected; do
  [[ -n $file ]] || continue
  target=$dest/$file
  check_sum=1
  if [[ $file =~ ^(.*)_part[0-9]+\.mat$ ]]; then
    target=$dest/${BASH_REMATCH[1]}.mat
    check_sum=0
  fi
  if [[ $check_sum == 1 && -f $target && $(sha256 "$target") == "$expected" ]]; then
    echo "ok       $file (already present)"
    ok=$((ok + 1))
    continue
  fi
  url=$base_url/$number.mat
  tmp=$(mktemp "$dest/.fetch.XXXXXX")
  if ! curl -fsSL --retry 3 --connect-timeout 30 -o "$tmp" "$url"; then
    echo "FAILED   $file: download of $url failed" >&2
    rm -f "$tmp"; tmp=""
    failed=$((failed + 1))
    continue
  fi
  if [[ $check_sum == 0 ]]; then
    mv "$tmp" "$target"; tmp=""
    echo "UNVERIFIED $file: a piece of record $number, made by the manifest's author; the whole" \
         "record is saved as $(basename "$target"), its checksum cannot be compared" >&2
    unverified=$((unverified + 1))
    continue
  fi
  actual=$(sha256 "$tmp")
  if [[ $actual != "$expected" ]]; then
    mv "$tmp" "$target.sha256-mismatch"; tmp=""
    echo "MISMATCH $file: $url has sha256 $actual, the manifest expects $expected;" \
         "kept as $file.sha256-mismatch (the site may have changed the file)" >&2
    mismatched=$((mismatched + 1))
    continue
  fi
  mv "$tmp" "$target"; tmp=""
  echo "ok       $file"
  ok=$((ok + 1))
done <<< "$rows"

echo "fetch-cwru: $ok verified, $mismatched checksum mismatches, $failed failed downloads," \
     "$unverified unverified pieces, in $dest"
[[ $mismatched == 0 && $failed == 0 ]]
