#!/usr/bin/env python3
"""Writes the meshes the effect scenes place (run from this folder): sphere.obj, a unit sphere of
32 x 16 quads with its vertex normals (vn, for smooth shading), and cube.obj, the cube
[-1, 1]^3 with outward faces."""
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

sphere("sphere.obj")
cube("cube.obj")
