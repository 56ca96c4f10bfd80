#!/usr/bin/env python3
"""check_vti.py OUT: reads the grids tests/io/vti_study.lua wrote into OUT
(VTK ImageData .vti, inline base64 of a UInt64 byte count and little-endian
Float64 values, as ParaView decodes them) with xml.etree and base64, and
checks the geometry, the sampled shear flow u = rate (y - L/2) e_x and that
the CSV holds the same numbers."""
import base64
import csv
import json
import os
import struct
import sys
import xml.etree.ElementTree as ET

out = sys.argv[1]
with open(os.path.join(out, "summary.json")) as f:
    summary = json.load(f)
assert summary["status"] == "ok", summary
R = summary["results"]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def read_vti(path):
    root = ET.parse(path).getroot()
    assert root.get("type") == "ImageData" and root.get("header_type") == "UInt64", path
    assert root.get("byte_order") == "LittleEndian", path
    image = root.find("ImageData")
    extent = [int(v) for v in image.get("WholeExtent").split()]
    check(root.find("ImageData/Piece").get("Extent") == image.get("WholeExtent"), f"{path}: one piece")
    n = [extent[1] - extent[0] + 1, extent[3] - extent[2] + 1, extent[5] - extent[4] + 1]
    origin = [float(v) for v in image.get("Origin").split()]
    spacing = [float(v) for v in image.get("Spacing").split()]
    count = n[0] * n[1] * n[2]
    arrays = {}
    for da in root.iter("DataArray"):
        name = da.get("Name")
        if da.get("format") == "ascii":
            arrays[name] = [float(v) for v in da.text.split()]
            continue
        check(da.get("format") == "binary" and da.get("type") == "Float64", f"{path}: {name} format")
        raw = base64.b64decode(da.text.strip())
        (nbytes,) = struct.unpack("<Q", raw[:8])
        comps = int(da.get("NumberOfComponents", "1"))
        check(nbytes == len(raw) - 8, f"{path}: {name}: header says {nbytes} bytes, {len(raw) - 8} follow")
        check(nbytes == count * comps * 8, f"{path}: {name}: {nbytes} bytes for {count} x {comps} values")
        values = struct.unpack(f"<{nbytes // 8}d", raw[8:])
        arrays[name] = [values[i * comps:(i + 1) * comps] for i in range(count)] if comps > 1 else list(values)
    # Point k = i + nx (j + ny l), VTK order.
    points = [(origin[0] + spacing[0] * (k % n[0]), origin[1] + spacing[1] * ((k // n[0]) % n[1]),
               origin[2] + spacing[2] * (k // (n[0] * n[1]))) for k in range(count)]
    return n, origin, spacing, points, arrays


L, rate = R["L"], R["rate"]
n, origin, spacing, points, a = read_vti(os.path.join(out, "grid.vti"))
check(n == [21, 17, 1], f"grid.vti: {n} points")
check(abs(origin[0] + 0.1 * L) < 1e-15 and abs(origin[1] + 0.2 * L) < 1e-15 and origin[2] == 0, f"origin {origin}")
check(abs(spacing[0] - 1.2 * L / 20) < 1e-15 and abs(spacing[1] - 1.4 * L / 16) < 1e-15, f"spacing {spacing}")
check(sorted(a) == ["TimeValue", "density", "pressure", "shear_rate", "velocity"], f"grid.vti arrays {sorted(a)}")
check(a["TimeValue"] == [R["t"]], f"TimeValue {a['TimeValue']}")
u = rate * L / 2
for k, (x, y, _) in enumerate(points):
    vx, vy, vz = a["velocity"][k]
    check(abs(vx - rate * (y - L / 2)) < 1e-12 * u and abs(vy) < 1e-12 * u and vz == 0,
          f"point {k} at ({x}, {y}): velocity {a['velocity'][k]}")
    check(abs(a["shear_rate"][k] / rate - 1) < 1e-11, f"point {k}: shear rate {a['shear_rate'][k]}")
with open(os.path.join(out, "copy.vti")) as f1, open(os.path.join(out, "grid.vti")) as f2:
    check(f1.read() == f2.read(), "slurry.write_vti and grid:write_vti write the same file")
with open(os.path.join(out, "grid.csv")) as f:
    rows = list(csv.DictReader(f))
check(len(rows) == R["count"] == len(points), f"{len(rows)} CSV rows for {R['count']} points")
check(list(rows[0]) == ["x", "y", "vx", "vy", "shear_rate", "density", "pressure"], f"CSV columns {list(rows[0])}")
for k, row in enumerate(rows):
    check(abs(float(row["x"]) - points[k][0]) < 1e-15 and abs(float(row["y"]) - points[k][1]) < 1e-15,
          f"CSV row {k}: point")
    check(float(row["vx"]) == a["velocity"][k][0] and float(row["shear_rate"]) == a["shear_rate"][k]
          and float(row["density"]) == a["density"][k], f"CSV row {k}: values differ from the .vti")

with open(os.path.join(out, "short.csv")) as f:
    short = list(csv.DictReader(f))
check(len(short) == len(rows) and all(abs(float(s["vx"]) - float(r["vx"])) <= 5e-4 * abs(float(r["vx"]))
                                      and len(s["vx"].lstrip("-").replace(".", "").split("e")[0].lstrip("0")) <= 4
                                      for s, r in zip(short, rows)), "write_csv{digits = 4}")

n, origin, spacing, points, a = read_vti(os.path.join(out, "slab.vti"))
check(n == [5, 6, 1] and origin[2] == 0.5 * L, f"slab.vti: {n} points at z = {origin[2]}")
check(sorted(a) == ["TimeValue", "pressure", "velocity"], f"slab.vti arrays {sorted(a)}")
check(all(abs(v[0] - rate * (p[1] - L / 2)) < 1e-12 * u for v, p in zip(a["velocity"], points)), "slab velocity")
leftovers = [f for d, _, fs in os.walk(out) for f in fs if f.endswith(".tmp")]
check(not leftovers, f"temporary files left: {leftovers}")

if failures:
    print("\n".join(failures[:20]))
    sys.exit(1)
print(f"{out}: grids check out ({R['count']} + {R['count3']} points)")
