#!/usr/bin/env python3
"""Independent check of a jetpick .vtp particle file: parses the VTK XML and its base64 blocks with
the standard library and numpy (not jetpick's own code).

usage: check_vtp.py FILE.vtp EXPECTED.csv
EXPECTED.csv holds x,y,z,vx,vy,vz,p_MPa,rho per particle, in file order.
"""
import base64
import sys
import xml.etree.ElementTree as ET

import numpy as np

TYPES = {"Float32": np.float32, "Int64": np.int64, "UInt32": np.uint32}


def block(element):
    """Decodes one inline binary block: a base64 UInt32 byte count, then the base64 data."""
    text = element.text.strip()
    head = base64.b64decode(text[:8])
    nbytes = int(np.frombuffer(head, dtype=np.uint32)[0])
    data = base64.b64decode(text[8:])
    assert len(data) == nbytes, f"{element.get('Name')}: {len(data)} bytes, header says {nbytes}"
    return np.frombuffer(data, dtype=TYPES[element.get("type")])


def main():
    root = ET.parse(sys.argv[1]).getroot()
    assert root.get("type") == "PolyData"
    piece = root.find("PolyData/Piece")
    n = int(piece.get("NumberOfPoints"))
    assert int(piece.get("NumberOfVerts")) == n
    arrays = {a.get("Name"): block(a) for a in piece.iter("DataArray")}
    expected = np.loadtxt(sys.argv[2], delimiter=",", ndmin=2)
    assert expected.shape == (n, 8), f"{expected.shape} against {n} points"
    pts = arrays["Points"].reshape(n, 3)
    assert np.allclose(pts, expected[:, 0:3], rtol=1e-6, atol=1e-9), "points"
    assert np.allclose(arrays["velocity"].reshape(n, 3), expected[:, 3:6], rtol=1e-6), "velocity"
    assert np.allclose(arrays["pressure_MPa"], expected[:, 6], rtol=1e-6), "pressure"
    assert np.allclose(arrays["density"], expected[:, 7], rtol=1e-6), "density"
    assert (arrays["connectivity"] == np.arange(n)).all() and (arrays["offsets"] == np.arange(1, n + 1)).all()


if __name__ == "__main__":
    main()
