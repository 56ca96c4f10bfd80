#!/usr/bin/env python3
"""check_vtu.py OUT: reads the snapshots tests/io/vtu_study.lua wrote into OUT
with xml.etree and base64 (the way ParaView's reader decodes them: one base64
stream of a UInt64 byte count and the little-endian values) and checks their
structure and values against the study's summary.json."""
import base64
import json
import math
import os
import struct
import sys
import xml.etree.ElementTree as ET

out = sys.argv[1]
with open(os.path.join(out, "summary.json")) as f:
    summary = json.load(f)
assert summary["status"] == "ok", summary
R = summary["results"]
FORMATS = {"Float64": "d", "Int64": "q", "Int32": "i", "UInt8": "B"}
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def read_vtu(path):
    root = ET.parse(path).getroot()
    assert root.get("type") == "UnstructuredGrid" and root.get("header_type") == "UInt64", path
    assert root.get("byte_order") == "LittleEndian", path
    piece = root.find("UnstructuredGrid/Piece")
    n = int(piece.get("NumberOfPoints"))
    check(int(piece.get("NumberOfCells")) == n, f"{path}: one cell per point")
    arrays = {}
    for da in root.iter("DataArray"):
        name = da.get("Name")
        if da.get("format") == "ascii":
            arrays[name] = [float(v) for v in da.text.split()]
            continue
        assert da.get("format") == "binary", (path, name)
        raw = base64.b64decode(da.text.strip())
        (nbytes,) = struct.unpack("<Q", raw[:8])
        code = FORMATS[da.get("type")]
        size = struct.calcsize(code)
        comps = int(da.get("NumberOfComponents", "1"))
        check(nbytes == len(raw) - 8, f"{path}: {name}: header says {nbytes} bytes, {len(raw) - 8} follow")
        check(nbytes == n * comps * size, f"{path}: {name}: {nbytes} bytes for {n} x {comps} values")
        values = struct.unpack(f"<{nbytes // size}{code}", raw[8:])
        arrays[name] = [values[i * comps:(i + 1) * comps] for i in range(n)] if comps > 1 else list(values)
    check(list(arrays["connectivity"]) == list(range(n)), f"{path}: connectivity")
    check(list(arrays["offsets"]) == list(range(1, n + 1)), f"{path}: offsets")
    check(set(arrays["types"]) <= {1}, f"{path}: vertex cells")
    return n, arrays


def read_pvd(path):
    root = ET.parse(path).getroot()
    assert root.get("type") == "Collection", path
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


L, rate, n_side = R["L"], R["rate"], R["n"]
N, members = R["particles"], R["members"]

# The start: a perfect lattice in simple shear, the body on its rigid motion.
n, a = read_vtu(os.path.join(out, "start.vtu"))
check(n == N, f"start.vtu: {n} points, the scene has {N}")
check(set(a) >= {"Points", "velocity", "density", "pressure", "body_id", "shear_rate", "TimeValue"},
      f"start.vtu arrays: {sorted(a)}")
check(a["TimeValue"] == [0.0], "start.vtu: TimeValue 0")
dx = L / n_side
check(all(p[2] == 0.0 for p in a["Points"]), "2D points at z = 0")
check(a["Points"][0][:2] == (0.5 * dx, 0.5 * dx), f"first particle at {a['Points'][0]}")
check(a["Points"][n_side + 1][:2] == (1.5 * dx, 1.5 * dx), f"particle {n_side + 1} at {a['Points'][n_side + 1]}")
check(sum(1 for b in a["body_id"] if b == 0) == members, "body_id 0 on the body's members")
check(sum(1 for b in a["body_id"] if b == -1) == N - members, "body_id -1 on the fluid")
for i in range(N):
    x, y, _ = a["Points"][i]
    vx, vy, vz = a["velocity"][i]
    if a["body_id"][i] == -1:
        check(vx == rate * (y - 0.5 * L) and vy == 0 and vz == 0, f"fluid particle {i}: v = {a['velocity'][i]}")
    check(abs(a["density"][i] / 1000 - 1) < 1e-9, f"particle {i}: density {a['density'][i]}")
check(max(abs(p) for p in a["pressure"]) < 1e-3, "pressure ~0 on the lattice")

# The series: a snapshot at t = 0 and at the first step at or after each 0.05 / rate.
series = read_pvd(os.path.join(out, "series", "cell.pvd"))
bodies = read_pvd(os.path.join(out, "series", "cell_bodies.pvd"))
check(len(series) == 5 and len(bodies) == 5, f"{len(series)} particle and {len(bodies)} body snapshots, expected 5")
for k, (t, name) in enumerate(series):
    check(name == f"cell_{k:06d}.vtu", f"series entry {k}: {name}")
    check(t >= k * 0.05 / rate - 1e-12 and t < k * 0.05 / rate + 0.01 / rate, f"snapshot {k} at t = {t}")
    n, a = read_vtu(os.path.join(out, "series", name))
    check(n == N and sorted(a) == sorted(["TimeValue", "Points", "velocity", "density", "body_id",
                                          "connectivity", "offsets", "types"]), f"{name}: fields {sorted(a)}")
    check(a["TimeValue"] == [t], f"{name}: TimeValue {a['TimeValue']} against the .pvd's {t}")

# The end: the bodies file holds the state the script saw.
n, b = read_vtu(os.path.join(out, "end_bodies.vtu"))
check(n == 1, "one body")
check(b["Points"][0] == (R["body_x"], R["body_y"], 0.0), f"body centre {b['Points'][0]}")
check(b["angular_velocity"][0] == (0.0, 0.0, R["body_omega"]), f"angular velocity {b['angular_velocity'][0]}")
check(b["axis"][0][:2] == (R["axis_x"], R["axis_y"]), f"axis {b['axis'][0]}")
check(b["body_id"] == [0], "body id")
check(b["TimeValue"] == [R["t_end"]], "end time")
n, e = read_vtu(os.path.join(out, "end.vtu"))
check(sorted(e) == sorted(["TimeValue", "Points", "velocity", "density", "pressure", "body_id", "particle_id",
                           "connectivity", "offsets", "types"]), f"default fields: {sorted(e)}")
# The particles are renumbered as the run goes; particle_id is the number each was built with.
check(sorted(e["particle_id"]) == list(range(N)), "particle_id: each built particle once")

# 3D, default path and fields (no body_id without bodies).
s3 = read_pvd(os.path.join(out, "snapshots", "particles.pvd"))
check(len(s3) == 3, f"{len(s3)} 3D snapshots")
n, a = read_vtu(os.path.join(out, "snapshots", s3[-1][1]))
check(n == R["particles3"] and "body_id" not in a, "3D snapshot")
check(any(p[2] != 0 for p in a["Points"]), "3D points use z")
check(not os.path.exists(os.path.join(out, "snapshots", "particles_bodies.pvd")), "no bodies file without bodies")
leftovers = [f for d, _, fs in os.walk(out) for f in fs if f.endswith(".tmp")]
check(not leftovers, f"temporary files left: {leftovers}")

if failures:
    print("\n".join(failures[:20]))
    sys.exit(1)
print(f"{out}: snapshots check out ({N} particles, {len(series)} in the series)")
