import os, json, sys
src = sys.argv[1]
out = []
for name in sorted(os.listdir(src)):
    data = open(os.path.join(src, name), 'rb').read()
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
