#!/usr/bin/env python3
"""Independent check of a jetpick .vtu file with meshio (not jetpick's own code).

usage: check_vtu.py FILE.vtu NCELLS A11 A12 A13 A21 A22 A23 A31 A32 A33 H EPSF

Checks: the cell count and type, that the point data `displacement` equals A x at every point,
and that cell data `damage` equals the tensile damage set by the test, min(1, x_c / (20 h)) where
x_c is the cell centre's x (the test sets crack strain = eps_f * x_c / (20 h)); that `crack_strain`
is that crack strain and `crack_normal` is (cos 0.1 i, sin 0.1 i, 0) in cell column i = floor(x_c / h).
"""
import sys

import meshio
import numpy as np


def main():
    path, ncells = sys.argv[1], int(sys.argv[2])
    a = np.array([float(v) for v in sys.argv[3:12]]).reshape(3, 3)
    h = float(sys.argv[12])
    mesh = meshio.read(path)
    hexes = [c for c in mesh.cells if c.type == "hexahedron"]
    assert len(hexes) == 1, f"expected one hexahedron block, got {[c.type for c in mesh.cells]}"
    cells = hexes[0].data
    assert cells.shape == (ncells, 8), f"cells {cells.shape}, expected ({ncells}, 8)"
    pts = mesh.points
    disp = mesh.point_data["displacement"]
    expected = pts @ a.T
    err = np.abs(disp - expected).max() / np.abs(expected).max()
    assert err < 1e-5, f"displacement differs from A x by {err}"
    # Each hexahedron is a unit cube of edge h in VTK order: check the corner ordering.
    first = pts[cells[0]]
    d = first - first[0]
    want = h * np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]])
    assert np.allclose(d, want, atol=1e-9), f"corner order {d / h}"
    centres = pts[cells].mean(axis=1)
    damage = mesh.cell_data["damage"][0]
    want = np.minimum(1.0, centres[:, 0] / (20 * h))
    err = np.abs(damage - want).max()
    assert err < 1e-5, f"damage differs by {err}"
    epsf = float(sys.argv[13])
    strain = mesh.cell_data["crack_strain"][0]
    err = np.abs(strain - epsf * want).max() / epsf
    assert err < 1e-5, f"crack strain differs by {err} eps_f"
    normal = mesh.cell_data["crack_normal"][0]
    turn = 0.1 * np.floor(centres[:, 0] / h)
    err = np.abs(normal - np.stack([np.cos(turn), np.sin(turn), 0 * turn], axis=1)).max()
    assert normal.shape == (ncells, 3) and err < 1e-6, f"crack normal differs by {err}"
    for name in ("von_mises_MPa", "pressure_MPa", "plastic_strain"):
        assert name in mesh.cell_data, f"missing cell data {name}"
    print(f"ok: {ncells} cells, {len(pts)} points")


if __name__ == "__main__":
    main()
