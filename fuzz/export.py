"""Turns a libFuzzer corpus directory into tests/data/fuzz_corpus.jsonl.

Usage: python3 fuzz/export.py fuzz/corpus/paths tests/data/fuzz_corpus.jsonl

Each file's first byte picks the path (modulo PATHS, as in
fuzz_targets/paths.rs: the number of paths tests/support/fuzz_paths.rs has)
and the rest is the input; files that are not UTF-8 after that byte are
skipped (the target skips them too). Until 2026-12 there were 6 paths (the
byte modulo 6): a raw corpus from then picks other paths now, so rebuild one
from the committed JSONL (first byte = the path number) before fuzzing. Minimise first:
`cargo fuzz cmin paths` or the binary's `-merge=1 NEW_DIR OLD_DIR`.
A merge keeps what covers this build's code; to keep inputs found on earlier
builds too, take the union of the new export and the committed file (as on
2026-12-20: 5,976 committed, 5,846 merged, 6,475 in the union; on 2026-12-21,
with paths 6-9 new: 6,475 committed, 9,458 merged, 12,317 in the union, less
three exercise files whose 2,000,000-combination draws took 0.2-0.3 s each,
which tests/homework.rs keeps trying).
"""
import os, json, sys
PATHS = 10
src = sys.argv[1]
out = []
for name in sorted(os.listdir(src)):
    path = os.path.join(src, name)
    if not os.path.isfile(path):
        continue
    data = open(path, 'rb').read()
    if not data:
        continue
    try:
        text = data[1:].decode('utf-8')
    except UnicodeDecodeError:
        continue
    out.append((data[0] % PATHS, text))
out.sort(key=lambda x: (x[0], len(x[1]), x[1]))
seen = set()
with open(sys.argv[2], 'w') as f:
    for p, t in out:
        if (p, t) in seen: continue
        seen.add((p, t))
        f.write(json.dumps({"path": p, "input": t}, ensure_ascii=False) + "\n")
print(len(seen), "cases", {p: sum(1 for q, _ in seen if q == p) for p in range(PATHS)})
