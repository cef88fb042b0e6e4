"""Turns a libFuzzer corpus directory into tests/data/fuzz_corpus.jsonl.

Usage: python3 fuzz/export.py fuzz/corpus/paths tests/data/fuzz_corpus.jsonl

Each file's first byte picks the path (modulo 6, as in
fuzz_targets/paths.rs) and the rest is the input; files that are not UTF-8
after that byte are skipped (the target skips them too). Minimise first:
`cargo fuzz cmin paths` or the binary's `-merge=1 NEW_DIR OLD_DIR`.
A merge keeps what covers this build's code; to keep inputs found on earlier
builds too, take the union of the new export and the committed file (as on
2026-12-20: 5,976 committed, 5,846 merged, 6,475 in the union).
"""
import os, json, sys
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
    out.append((data[0] % 6, text))
out.sort(key=lambda x: (x[0], len(x[1]), x[1]))
seen = set()
with open(sys.argv[2], 'w') as f:
    for p, t in out:
        if (p, t) in seen: continue
        seen.add((p, t))
        f.write(json.dumps({"path": p, "input": t}, ensure_ascii=False) + "\n")
print(len(seen), "cases", {p: sum(1 for q, _ in seen if q == p) for p in range(6)})
