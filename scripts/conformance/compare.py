"""Two sets of golden answers, file by file and key by key."""

import json


def answer_files(golden):
    return {p.relative_to(golden).as_posix(): p for p in golden.rglob("*.json")}


def differences(ours, theirs, where=""):
    """The key paths (`flatten.signatures.<root>`) at which two answers
    differ: objects are compared key by key, anything else whole."""
    if isinstance(ours, dict) and isinstance(theirs, dict):
        found = []
        for key in sorted(set(ours) | set(theirs)):
            inner = f"{where}.{key}" if where else key
            if key not in ours:
                found.append(f"{inner}: missing here")
            elif key not in theirs:
                found.append(f"{inner}: not in the reference")
            else:
                found += differences(ours[key], theirs[key], inner)
        return found
    if ours != theirs:
        return [f"{where or '(whole answer)'}: differs"]
    return []


def compare(golden, reference_golden, out, shown_per_file=5):
    """Writes every difference between `golden` and `reference_golden` to
    `out`; returns how many files differ."""
    ours, theirs = answer_files(golden), answer_files(reference_golden)
    bad = 0
    for name in sorted(set(ours) | set(theirs)):
        if name not in ours:
            found = ["no answer written here"]
        elif name not in theirs:
            found = ["no reference answer"]
        else:
            found = differences(load(ours[name]), load(theirs[name]))
        if found:
            bad += 1
            print(f"{name}:", file=out)
            for line in found[:shown_per_file]:
                print(f"  {line}", file=out)
            if len(found) > shown_per_file:
                print(f"  ... and {len(found) - shown_per_file} more", file=out)
    print(f"{len(set(ours) | set(theirs)) - bad} answer files equal, {bad} differ", file=out)
    return bad


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)
