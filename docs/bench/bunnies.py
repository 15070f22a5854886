#!/usr/bin/env python3
"""A scene file of N instances of bunny.obj (default 145: 10,070,395 triangles) on a lattice 12
wide, 12 deep, 0.25 apart, the large scene of docs/large-scenes.md. Paths are relative to the
scene file, so write it beside bunny.obj:  python3 docs/bench/bunnies.py [N] > DIR/bunnies.json"""
import json
import sys

n = int(sys.argv[1]) if len(sys.argv) > 1 else 145
meshes = [{"file": "bunny.obj", "transform": {"translate": [x * 0.25, y * 0.25, z * 0.25]}}
          for z in range(n // 144 + 1) for y in range(12) for x in range(12)][:n]
print(json.dumps({"meshes": meshes}, indent=1))
