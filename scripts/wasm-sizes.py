#!/usr/bin/env python3
"""The web bundle's sizes, raw and gzip (level 9): each file of web/pkg and web/pkg-engine
(or the files given), each wasm's sections, and, when a wasm keeps its name section
(`KEEP_NAMES=1 scripts/build-web.sh`), its code bytes by crate. The sizes in bench/results.md come from
it. usage: scripts/wasm-sizes.py [FILE ...] [--top N]"""
import collections
import glob
import gzip
import os
import re
import sys
import zlib

def leb(b, i):
    r = s = 0
    while True:
        x = b[i]; i += 1
        r |= (x & 0x7f) << s; s += 7
        if x < 0x80: return r, i

def main():
    args = sys.argv[1:]
    top = 25
    if "--top" in args:
        k = args.index("--top")
        top = int(args[k + 1])
        del args[k:k + 2]
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if not args:
        for d in ("web", "web/pkg", "web/pkg-engine"):
            for f in sorted(glob.glob(os.path.join(root, d, "*.js"))):
                b = open(f, "rb").read()
                print(f"{os.path.relpath(f, root)}: {len(b):,} bytes, gzip {len(gzip.compress(b, 9)):,}")
            args += sorted(glob.glob(os.path.join(root, d, "*.wasm")))
    for path in args:
        module(path, top)


def module(path, top):
    b = open(path, "rb").read()
    i = 8
    secs = []
    while i < len(b):
        sid = b[i]; i += 1
        size, i = leb(b, i)
        secs.append((sid, i, size))
        i += size
    names = {}
    nimports = 0
    bodies = []
    for sid, off, size in secs:
        if sid == 2:  # imports: count functions
            n, j = leb(b, off)
            for _ in range(n):
                l, j = leb(b, j); j += l
                l, j = leb(b, j); j += l
                kind = b[j]; j += 1
                if kind == 0:
                    _, j = leb(b, j); nimports += 1
                elif kind == 1:
                    j += 1; fl, j = leb(b, j); _, j = leb(b, j)
                    if fl & 1: _, j = leb(b, j)
                elif kind == 2:
                    fl, j = leb(b, j); _, j = leb(b, j)
                    if fl & 1: _, j = leb(b, j)
                elif kind == 3:
                    j += 2
        if sid == 10:
            n, j = leb(b, off)
            for k in range(n):
                l, j2 = leb(b, j)
                bodies.append((nimports + k, j2 + l - j))
                j = j2 + l
        if sid == 0:
            l, j = leb(b, off)
            nm = b[j:j + l].decode(); j += l
            if nm == "name":
                end = off + size
                while j < end:
                    sub = b[j]; j += 1
                    ssz, j = leb(b, j)
                    if sub == 1:
                        n, k = leb(b, j)
                        for _ in range(n):
                            idx, k = leb(b, k)
                            l, k = leb(b, k)
                            names[idx] = b[k:k + l].decode("utf-8", "replace"); k += l
                    j += ssz
    kinds = {0: "custom", 1: "type", 2: "import", 3: "function", 5: "memory", 6: "global",
             7: "export", 9: "elem", 10: "code", 11: "data", 12: "datacount"}
    print(f"{os.path.relpath(path)}: {len(b):,} bytes, gzip {len(gzip.compress(b, 9)):,}")
    for sid, off, size in secs:
        part = b[off:off + size]
        print(f"  section {kinds.get(sid, sid):9} {size:>10,}  gzip {len(zlib.compress(part, 9)):>9,}")
    if not names:
        print("  (no name section: build with KEEP_NAMES=1)")
        return
    by = collections.Counter()
    for idx, sz in bodies:
        n = names.get(idx, "?")
        m = re.search(r"(?:<|^|\b)_?([a-z_][a-z0-9_]*)::", n)
        crate = m.group(1) if m else n.split("::")[0][:40]
        by[crate] += sz
    total = sum(by.values())
    print(f"  code by crate (of {total:,} bytes):")
    for c, sz in by.most_common(top):
        print(f"    {c:30} {sz:>10,}  {100 * sz / total:5.1f}%")

main()
