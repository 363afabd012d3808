#!/usr/bin/env python3
"""Drops the `name` custom section (function names for stack traces, about 0.5 MB) from a
wasm module in place, after wasm-bindgen has read everything it needs. A panic's call stack
then names functions by index. usage: strip-wasm-names.py FILE.wasm"""
import sys


def leb(b, i):
    r = s = 0
    while True:
        x = b[i]
        i += 1
        r |= (x & 0x7F) << s
        s += 7
        if x < 0x80:
            return r, i


def main(path):
    b = open(path, "rb").read()
    if b[:4] != b"\0asm":
        sys.exit(f"{path}: not a wasm module")
    out = bytearray(b[:8])
    i = 8
    while i < len(b):
        start = i
        sid = b[i]
        size, j = leb(b, i + 1)
        end = j + size
        keep = True
        if sid == 0:
            n, k = leb(b, j)
            keep = b[k : k + n] != b"name"
        if keep:
            out += b[start:end]
        i = end
    open(path, "wb").write(out)


if __name__ == "__main__":
    main(sys.argv[1])
