#!/usr/bin/env python3
"""Craft hostile partials and checkpoints for the tests: change a field,
then recompute the FNV-1a checksum, as an attacker can, so that the change
reaches the program's validation instead of its checksum test.

usage: craft.py tag IN OUT TEXT      replace a partial's tag by TEXT
                                     (\\n, \\x1b: escapes; the head is kept)
       craft.py tag-append IN OUT TEXT   append TEXT to a partial's tag
       craft.py count IN OUT N       set a checkpoint's chunk count to N
       craft.py slot IN OUT N        move a checkpoint's first chunk to slot N
"""
import struct
import sys

HEAD = b"fracdamp-ensemble 1\n"


def fnv1a(data):
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def seal(body):
    return body + struct.pack("=Q", fnv1a(body))


def retag(data, make):
    """The partial with its tag (found by its head; its length is the word
    before it) replaced by make(old_tag)."""
    at = data.index(HEAD)
    (length,) = struct.unpack_from("=Q", data, at - 8)
    old = data[at:at + length]
    new = make(old)
    pad = lambda n: (8 - n % 8) % 8
    body = (data[:at - 8] + struct.pack("=Q", len(new)) + new + b"\0" * pad(len(new)) +
            data[at + length + pad(length):-8])
    return seal(body)


def main():
    kind, src, dst, arg = sys.argv[1:5]
    data = open(src, "rb").read()
    text = arg.encode().decode("unicode_escape").encode("latin-1")  # \n, \x1b
    if kind == "tag":
        out = retag(data, lambda old: HEAD + text)
    elif kind == "tag-append":
        out = retag(data, lambda old: old + text)
    elif kind == "count":
        out = seal(data[:8] + struct.pack("=Q", int(arg)) + data[16:-8])
    elif kind == "slot":  # header of 4 words, then (index, size, partial) per chunk
        out = seal(data[:32] + struct.pack("=Q", int(arg)) + data[40:-8])
    else:
        sys.exit("unknown kind " + kind)
    open(dst, "wb").write(out)


if __name__ == "__main__":
    main()
