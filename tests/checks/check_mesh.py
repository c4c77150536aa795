#!/usr/bin/env python3
"""Independent check of a jetpick groove mesh (.ply or .stl) with meshio.

usage: check_mesh.py FILE NTRIANGLES VOLUME_MM3 REL_TOL

Checks the triangle count and the enclosed volume (divergence theorem on meshio's arrays).
"""
import sys

import meshio
import numpy as np


def main():
    path, ntri, volume, tol = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
    mesh = meshio.read(path)
    tris = np.concatenate([c.data for c in mesh.cells if c.type == "triangle"])
    assert tris.shape == (ntri, 3), f"triangles {tris.shape}, expected ({ntri}, 3)"
    p = mesh.points.astype(float)
    a, b, c = p[tris[:, 0]], p[tris[:, 1]], p[tris[:, 2]]
    v = np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0
    assert abs(v - volume) <= tol * abs(volume), f"volume {v} mm^3, expected {volume}"
    print(f"ok: {ntri} triangles, volume {v:.6g} mm^3")


if __name__ == "__main__":
    main()
