#!/usr/bin/env python3
"""Writes the meshes the effect scenes place (run from this folder): sphere.obj, a unit sphere of
32 x 16 quads with its vertex normals (vn, for smooth shading), cube.obj, the cube
[-1, 1]^3 with outward faces, floor.obj, the quad [-1, 1]^2 at y = 0 facing up with texture
coordinates [0, 1]^2 (vt), and icosphere.obj, a unit icosphere of 1280 triangles with shared
vertices and no vn (its smooth normals are computed on loading)."""
import math

def sphere(path, nu=32, nv=16):
    lines = ["# unit sphere, %d x %d, with vertex normals (assets/scenes/meshes/make_meshes.py)" % (nu, nv)]
    for j in range(nv + 1):
        th = math.pi * j / nv
        for i in range(nu + 1):
            ph = 2 * math.pi * i / nu
            x, y, z = math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph)
            lines.append("v %.6f %.6f %.6f" % (x, y, z))
            lines.append("vn %.6f %.6f %.6f" % (x, y, z))
    idx = lambda i, j: j * (nu + 1) + i + 1
    for j in range(nv):
        for i in range(nu):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            if j == 0:
                lines.append("f %d//%d %d//%d %d//%d" % (a, a, c, c, d, d))
            elif j == nv - 1:
                lines.append("f %d//%d %d//%d %d//%d" % (a, a, b, b, c, c))
            else:
                lines.append("f %d//%d %d//%d %d//%d %d//%d" % (a, a, b, b, c, c, d, d))
    open(path, "w").write("\n".join(lines) + "\n")

def cube(path):
    v = [(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
    faces = [(1, 2, 4, 3), (5, 7, 8, 6), (1, 5, 6, 2), (3, 4, 8, 7), (1, 3, 7, 5), (2, 6, 8, 4)]
    lines = ["# cube [-1, 1]^3 (assets/scenes/meshes/make_meshes.py)"]
    lines += ["v %d %d %d" % p for p in v]
    lines += ["f %d %d %d %d" % f for f in faces]
    open(path, "w").write("\n".join(lines) + "\n")

def floor(path):
    lines = ["# quad [-1, 1]^2 at y = 0, facing +y, with texture coordinates (assets/scenes/meshes/make_meshes.py)"]
    lines += ["v -1 0 1", "v 1 0 1", "v 1 0 -1", "v -1 0 -1"]
    lines += ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1"]
    lines += ["f 1/1 2/2 3/3 4/4"]
    open(path, "w").write("\n".join(lines) + "\n")

def icosphere(path, levels=3):
    t = (1 + math.sqrt(5)) / 2
    unit = lambda p: tuple(c / math.sqrt(sum(x * x for x in p)) for c in p)
    verts = [unit(p) for p in [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
                               (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
             (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5),
             (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(levels):
        cache, nxt = {}, []
        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                verts.append(unit(tuple((verts[a][k] + verts[b][k]) / 2 for k in range(3))))
                cache[key] = len(verts) - 1
            return cache[key]
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            nxt += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = nxt
    lines = ["# unit icosphere, %d triangles, no normals (assets/scenes/meshes/make_meshes.py)" % len(faces)]
    lines += ["v %.6f %.6f %.6f" % p for p in verts]
    lines += ["f %d %d %d" % (a + 1, b + 1, c + 1) for a, b, c in faces]
    open(path, "w").write("\n".join(lines) + "\n")

sphere("sphere.obj")
cube("cube.obj")
floor("floor.obj")
icosphere("icosphere.obj")
