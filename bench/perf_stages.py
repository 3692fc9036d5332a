#!/usr/bin/python3
# CPU share per stage of a profiled lucent run: perf script output on stdin, e.g.
#   perf record -F 49 --call-graph=dwarf,16384 -o p.data lucent render ... && perf script -i p.data -F tid,ip,sym | python3 bench/perf_stages.py
# Each sample goes to the first stage of the list below that any of its frames names.
import sys, re, collections
stages = [  # (label, regex), most specific first
  ('area: DefaultRadius (grid + 10k knn)', r'index::DefaultRadius'),
  ('area: R-grid build', r'NeighbourGrid::Build'),
  ('area: count/knn per cell', r'EstimateAreaPerPoint'),
  ('area: group setup', r'EstimateAreaOfGroups'),
  ('splat buffer', r'BuildSplatBuffer'),
  ('multiplicities', r'MultiplicitiesFor'),
  ('point size auto', r'ChoosePointSize'),
  ('orientations', r'Orientations|SurfaceSample|NormalClusters'),
  ('normals', r'EstimateNormals|RunPass'),
  ('colour', r'Colourize|MeasureColour'),
  ('framing', r'ResolveCamera|FramingBounds'),
  ('drop non-finite', r'DropNonFinite'),
  ('render', r'TiledRasterizer|StochasticRenderer'),
  ('read', r'io::Read|ReadPly|DecodeBlock|ResizeColumns'),
  ('write image', r'WriteImage|Png'),
]
comp = [(l, re.compile(r)) for l, r in stages]
count = collections.Counter(); total = 0
stack = []
def flush():
    global total
    if not stack: return
    total += 1
    for l, r in comp:  # first stage in the list that any frame names
        if any(r.search(f) for f in stack):
            count[l] += 1; return
    count['other: ' + stack[0][:50]] += 1
for line in sys.stdin:
    if not line.strip():
        flush(); stack = []; continue
    if line[0] not in ' \t':
        continue
    parts = line.strip().split(None, 1)
    if len(parts) == 2: stack.append(parts[1])
flush()
for l, c in count.most_common(40): print(f"{100*c/total:6.1f}%  {c:6d}  {l}")
print(total, 'samples')
