#!/usr/bin/env python3
"""Print one line 'N passed, N failed' over meson test logs.

Each cmocka executable speaks TAP, so every case is counted ('ok' /
'not ok' lines); a plain test counts once by its result. Exit status 1 if
anything failed or nothing ran.
usage: summarize.py TESTLOG.json...
"""
import json
import re
import sys

TAP = re.compile(r"^(not ok|ok)\b", re.MULTILINE)


def count(path):
    passed = failed = skipped = 0
    with open(path, encoding="utf-8") as log:
        for line in log:
            test = json.loads(line)
            result = test["result"]
            cases = TAP.findall(test.get("stdout") or "")
            if cases and test.get("protocol", "") != "exitcode":
                ok = sum(1 for c in cases if c == "ok")
                passed += ok
                failed += len(cases) - ok
                if result not in ("OK", "EXPECTEDFAIL") and len(cases) == ok:
                    failed += 1  # crashed or timed out after its last case
            elif result == "SKIP":
                skipped += 1
            elif result in ("OK", "EXPECTEDFAIL"):
                passed += 1
            else:
                failed += 1
    return passed, failed, skipped


def main():
    totals = [0, 0, 0]
    for path in sys.argv[1:]:
        for i, n in enumerate(count(path)):
            totals[i] += n
    passed, failed, skipped = totals
    line = f"{passed} passed, {failed} failed"
    if skipped:
        line += f", {skipped} skipped"
    print(line)
    return 1 if failed or passed == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
