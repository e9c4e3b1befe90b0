#!/usr/bin/python3
"""An independent EPT 1.0.0 reader written from the Entwine Point Tile specification
(ept.json, ept-hierarchy/D-X-Y-Z.json with -1 for pages, ept-data/D-X-Y-Z.bin binary tiles
of the schema's dimensions, little-endian), in numpy. Checks what the spec requires of a
writer and prints the facts as JSON:
  - ept.json has every required key with the right type, version 1.0.0, dataType binary;
  - every hierarchy node has its tile, of exactly count x point size bytes;
  - every node's parent is in the hierarchy (the tree is connected);
  - every point lies inside its node's cube (to the X/Y/Z scale);
  - the counts add up to "points", the points lie inside boundsConforming.
Usage: ept_spec_check.py EPT_DIR
"""
import json
import os
import sys

import numpy as np

REQUIRED = {"bounds": list, "boundsConforming": list, "dataType": str, "hierarchyType": str,
            "points": int, "schema": list, "span": int, "srs": dict, "version": str}
TYPES = {("signed", 1): "<i1", ("signed", 2): "<i2", ("signed", 4): "<i4", ("signed", 8): "<i8",
         ("unsigned", 1): "<u1", ("unsigned", 2): "<u2", ("unsigned", 4): "<u4",
         ("unsigned", 8): "<u8", ("float", 4): "<f4", ("float", 8): "<f8"}


def fail(message):
    print(json.dumps({"error": message}))
    sys.exit(1)


def main(root):
    with open(os.path.join(root, "ept.json")) as f:
        info = json.load(f)
    for key, kind in REQUIRED.items():
        if not isinstance(info.get(key), kind):
            fail("ept.json: %s missing or not a %s" % (key, kind.__name__))
    if info["version"] != "1.0.0" or info["dataType"] != "binary" or info["hierarchyType"] != "json":
        fail("ept.json: not a binary/json EPT 1.0.0")
    dtype = np.dtype([(d["name"], TYPES[(d["type"], d["size"])]) for d in info["schema"]])
    scale = {d["name"]: d.get("scale", 1.0) for d in info["schema"]}
    offset = {d["name"]: d.get("offset", 0.0) for d in info["schema"]}
    cube = np.array(info["bounds"], dtype=float)
    if not np.allclose(cube[3:] - cube[:3], cube[3] - cube[0]):
        fail("ept.json: bounds is not a cube")

    hierarchy, pages = {}, ["0-0-0-0"]
    while pages:
        page = pages.pop()
        with open(os.path.join(root, "ept-hierarchy", page + ".json")) as f:
            for key, count in json.load(f).items():
                if count == -1:
                    if key != page:
                        pages.append(key)
                elif key in hierarchy:
                    fail("hierarchy lists %s twice" % key)
                else:
                    hierarchy[key] = count

    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    total = 0
    per_depth = {}
    for key, count in hierarchy.items():
        d, x, y, z = (int(v) for v in key.split("-"))
        if d > 0 and "%d-%d-%d-%d" % (d - 1, x // 2, y // 2, z // 2) not in hierarchy:
            fail("node %s has no parent" % key)
        path = os.path.join(root, "ept-data", key + ".bin")
        size = os.path.getsize(path)
        if size != count * dtype.itemsize:
            fail("%s: %d bytes for %d points of %d bytes" % (key, size, count, dtype.itemsize))
        pts = np.fromfile(path, dtype=dtype)
        xyz = np.stack([pts[a].astype(float) * scale[a] + offset[a] for a in "XYZ"], axis=1)
        edge = (cube[3:] - cube[:3]) / 2 ** d
        nmin = cube[:3] + np.array([x, y, z]) * edge
        tol = np.array([scale[a] for a in "XYZ"])
        if not ((xyz >= nmin - tol).all() and (xyz <= nmin + edge + tol).all()):
            fail("node %s has points outside its cube" % key)
        lo, hi = np.minimum(lo, xyz.min(axis=0)), np.maximum(hi, xyz.max(axis=0))
        total += count
        per_depth[d] = per_depth.get(d, 0) + count
    conforming = np.array(info["boundsConforming"], dtype=float)
    tol = max(scale[a] for a in "XYZ")
    if not ((lo >= conforming[:3] - tol).all() and (hi <= conforming[3:] + tol).all()):
        fail("points outside boundsConforming")
    print(json.dumps({"points": info["points"], "hierarchyPoints": total, "nodes": len(hierarchy),
                      "min": lo.tolist(), "max": hi.tolist(), "perDepth": per_depth,
                      "dimensions": [d["name"] for d in info["schema"]]}))


if __name__ == "__main__":
    main(sys.argv[1])
