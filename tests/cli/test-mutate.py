#!/usr/bin/env python3
"""Mutation test of the fracdamp program's inputs: valid record and PSD
files and valid option values, damaged at random (bytes flipped, inserted,
deleted, NULs, truncations, lines duplicated, swapped or dropped), each fed
to `fracdamp sample`. Every run must end in exit 0 with a whole CSV, exit 2
with one stderr line naming the option, or exit 3 (diverged) with one line;
after a failure no output file and no temporary file may exist. Nothing
else - a crash, a hang, exit 1, two lines, debris - is allowed. The random
generator has a fixed seed: the same mutations every run. TAP output, one
line per kind of input (failures list the inputs that broke the rule).

usage: test-mutate.py FRACDAMP_PROGRAM [MUTATIONS_PER_KIND]
"""
import math
import os
import random
import subprocess
import sys
import tempfile

BIN = os.path.abspath(sys.argv[1])
PER_KIND = int(sys.argv[2]) if len(sys.argv) > 2 else 300
RNG = random.Random(20261215)
ALPHABET = b"0123456789.,:eE+-x \t#\r\n\x00\xff" + bytes(range(32, 127))


def record_file():
    rows = "".join(f"{0.01 * i:.2f},{math.cos(0.7 * 0.01 * i):.10f}\n" for i in range(201))
    return ("# a record\n\nt,f\n" + rows).encode()


def psd_file():
    rows = "".join(f"{0.5 * k:g},{0.1 + 0.01 * k:g}\n" for k in range(61))
    return ("w,S\n" + rows).encode()


def mutate_bytes(data):
    data = bytearray(data)
    for _ in range(RNG.randint(1, 4)):
        op = RNG.randrange(8)
        pos = RNG.randrange(len(data) + 1) if data else 0
        if op == 0 and data:  # flip a byte
            data[min(pos, len(data) - 1)] = RNG.randrange(256)
        elif op == 1:  # insert a byte from the interesting alphabet
            data[pos:pos] = bytes([RNG.choice(ALPHABET)])
        elif op == 2 and data:  # delete a run
            del data[pos:pos + RNG.randint(1, 8)]
        elif op == 3:  # truncate
            del data[pos:]
        elif op == 4:  # a NUL
            data[pos:pos] = b"\x00"
        else:  # whole lines: duplicate, swap, drop, or a huge one
            lines = bytes(data).split(b"\n")
            i, j = RNG.randrange(len(lines)), RNG.randrange(len(lines))
            if op == 5:
                lines.insert(i, lines[j])
            elif op == 6:
                lines[i], lines[j] = lines[j], lines[i]
            elif RNG.random() < 0.2:
                lines.insert(i, b"9" * RNG.choice([100, 5000]))
            else:
                del lines[i]
            data = bytearray(b"\n".join(lines))
    return bytes(data)


# Option values worth damaging (a damaged --t-end or --dt could ask for an
# honest but very long run, which proves nothing about parsing).
VALUES = [("alpha", "0.3"), ("c", "1"), ("omega0", "1"), ("eps", "2"), ("x0", "0.01"),
          ("psd", "kanai-tajimi:15.6,0.6"), ("psd", "clough-penzien:15.6,0.6,1.5,0.6"),
          ("psd", "iso8608:C,20"), ("envelope", "shinozuka-sato:0.13,0.5"),
          ("envelope", "trapezoid:0.1,0.3,0.9"), ("grid", "compact:1e-6"), ("grid", "log:48:1e-4:30"),
          ("dw", "0.05"), ("M", "100"), ("seed", "7"), ("every", "50"), ("S0", "0.15")]


def mutate_text(text):
    raw = mutate_bytes(text.encode()).replace(b"\x00", b"")
    return raw.decode("latin-1")


def run(args, tmp):
    out = os.path.join(tmp, "out.csv")
    if os.path.exists(out):
        os.remove(out)
    try:
        proc = subprocess.run([BIN, "sample", "--t-end", "1", "--out", out] + args,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=60)
    except subprocess.TimeoutExpired:
        return "timed out"
    err = proc.stderr.decode("latin-1")
    lines = err.count("\n")
    debris = [n for n in os.listdir(tmp) if n.startswith(".fracdamp-")]
    if debris:
        return f"left {debris}"
    rc = proc.returncode
    if rc == 0:
        if not os.path.exists(out):
            return "exit 0 without the output"
        with open(out, "rb") as f:
            content = f.read()
        if not content.startswith(b"t,x,v\n") or not content.endswith(b"\n"):
            return "exit 0 with a broken CSV"
        return None
    if os.path.exists(out):
        return f"exit {rc} left the output"
    if rc == 2 and lines == 1 and err.startswith("fracdamp sample: --"):
        return None
    if rc == 3 and lines == 1 and "diverged" in err:
        return None
    return f"exit {rc}, {lines} stderr lines: {err.strip()[:200]!r}"


def main():
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "in.csv")
        for kind, base, option, extra in (
                ("record file", record_file(), "--forcing", ["--every", "50"]),
                ("PSD file", psd_file(), "--psd", ["--every", "50", "--M", "100", "--dw", "0.25"])):
            bad = []
            for _ in range(PER_KIND):
                data = mutate_bytes(base)
                with open(path, "wb") as f:
                    f.write(data)
                args = ([option, f"file:{path}"] if option == "--forcing"
                        else ["--psd", f"file:{path}"]) + extra
                problem = run(args, tmp)
                if problem:
                    bad.append(f"{data[:80]!r}...: {problem}")
            results.append((kind, bad))
        bad = []
        for _ in range(PER_KIND):
            option, value = RNG.choice(VALUES)
            damaged = mutate_text(value)
            args = [f"--{option}={damaged}", "--every", "50"]
            if option == "grid":
                args += ["--dt", "0.002"]
            problem = run(args, tmp)
            if problem:
                bad.append(f"--{option}={damaged!r}: {problem}")
        results.append(("option value", bad))
    for n, (kind, bad) in enumerate(results, 1):
        status = "ok" if not bad else "not ok"
        print(f"{status} {n} - {PER_KIND} mutated {kind}s: exit 0, 2 or 3 with one line, no debris")
        for line in bad[:10]:
            print(f"# {line}")
    print(f"1..{len(results)}")
    return 1 if any(bad for _, bad in results) else 0


if __name__ == "__main__":
    sys.exit(main())
