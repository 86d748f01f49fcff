#!/usr/bin/env python3
"""Checks that every #include of the project's own headers follows the layering of DESIGN §2:

  engine/core ← engine/{dsp, io} ← engine/sim ← engine/store ← engine/match, engine/build
  engine ← cli ← {server, offline} ;  client may use offline (diagctl simulate/calibrate)
  proto/ (generated messages + conversions) only in server/ and client/; no gRPC in engine/ or cli/

usage: tools/check-layering.py [REPO_ROOT]    exit 0 when clean, 1 listing each violation.
"""
import os
import re
import sys

# Folder → the project folders its files may include (besides itself). "bearingdx/" and
# "grpc/" are the generated protos; "tests/" is the test helpers.
ALLOWED = {
    "engine/core": {"engine/core"},
    "engine/dsp": {"engine/core"},
    "engine/io": {"engine/core"},
    "engine/sim": {"engine/core", "engine/dsp"},
    "engine/store": {"engine/core"},
    "engine/match": {"engine/core", "engine/dsp", "engine/store"},
    "engine/build": {"engine/core", "engine/dsp", "engine/sim", "engine/store"},
    "cli": {"engine/core", "engine/build"},
    "proto": {"engine/core", "bearingdx", "grpc"},
    "server": {"engine", "cli", "proto", "bearingdx", "grpc"},
    "offline": {"engine", "cli"},
    "client": {"engine", "cli", "proto", "offline", "bearingdx", "grpc"},
}
# Headers that mean gRPC or protobuf, never in the engine or cli/ (the engine's JSON codec of
# calibrations uses protobuf's JSON parser inside engine/sim/calibration_json.cc only).
RPC_HEADER = re.compile(r'#include <(grpc|grpcpp)/')
INCLUDE = re.compile(r'^\s*#include "([^"]+)"', re.M)


def owner(path):
    """The ALLOWED key that a repository-relative path belongs to, or None."""
    parts = path.split("/")
    if parts[0] == "engine" and len(parts) > 2:
        return "engine/" + parts[1]
    return parts[0] if parts[0] in ALLOWED else None


def permitted(src_owner, target):
    target_owner = owner(target) or target.split("/")[0]
    if target_owner == src_owner:
        return True
    for allowed in ALLOWED[src_owner]:
        if target_owner == allowed or target_owner.startswith(allowed + "/"):
            return True
    return False


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")
    violations = []
    checked = 0
    for top in ALLOWED:
        base = os.path.join(root, top)
        for dirpath, _, files in os.walk(base):
            for name in files:
                if not name.endswith((".h", ".cc")):
                    continue
                path = os.path.relpath(os.path.join(dirpath, name), root)
                src_owner = owner(path)
                if src_owner != top:
                    continue  # walked from a parent key (e.g. engine/ is not a key itself)
                with open(os.path.join(root, path), encoding="utf-8") as f:
                    text = f.read()
                checked += 1
                is_test = name.endswith("_test.cc")
                for target in INCLUDE.findall(text):
                    if is_test and target.startswith("tests/"):
                        continue  # tests may use the shared test helpers
                    if not permitted(src_owner, target):
                        violations.append("%s includes %s (%s may use: %s)" % (
                            path, target, src_owner, ", ".join(sorted(ALLOWED[src_owner]))))
                if (src_owner.startswith("engine/") or src_owner == "cli") and \
                        RPC_HEADER.search(text):
                    violations.append("%s includes gRPC (none in %s)" % (path, src_owner))
    for v in violations:
        print("layering: " + v)
    if checked == 0:
        print("layering: no source files found under " + root)
        return 1
    print("layering: %d files checked, %d violations" % (checked, len(violations)))
    return 1 if violations else 0


if __name__ == "__main__":
    sys.exit(main())
