"""Checks calibration histories for equality, wall times and run folders aside.
usage: same_history.py COUNT REFERENCE OTHER... — REFERENCE has COUNT evaluations and every
OTHER equals it; prints the count on success."""
import json
import sys


def load(path):
    out = []
    for line in open(path):
        record = json.loads(line)
        record.pop("wall_seconds")
        record.pop("run_folder")
        out.append(record)
    return out


count, reference, others = int(sys.argv[1]), load(sys.argv[2]), sys.argv[3:]
assert len(reference) == count, f"{sys.argv[2]}: {len(reference)} evaluations, expected {count}"
for path in others:
    assert load(path) == reference, f"{path}: the history differs from {sys.argv[2]}"
print(len(reference))
