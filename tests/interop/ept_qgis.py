#!/usr/bin/python3
"""Reads an EPT folder with QGIS (Debian's python3-qgis, QGIS 3.22's own "ept" point-cloud
provider) and prints what it found as JSON: the layer's validity, its point count and extent
(from ept.json), and every point it reads back through the provider's identify() over the
whole extent with no error allowed (so every node's tile is decoded), with their bounds.
Usage: QT_QPA_PLATFORM=offscreen ept_qgis.py EPT_DIR
"""
import json
import os
import sys

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
os.environ.setdefault("XDG_RUNTIME_DIR", "/tmp/traverse-qgis-runtime")
os.makedirs(os.environ["XDG_RUNTIME_DIR"], mode=0o700, exist_ok=True)

from qgis.core import (QgsApplication, QgsDoubleRange, QgsGeometry,  # noqa: E402
                       QgsPointCloudLayer, QgsRectangle)


def main(root):
    QgsApplication.setPrefixPath("/usr", True)
    app = QgsApplication([], False)
    app.initQgis()
    layer = QgsPointCloudLayer(os.path.join(root, "ept.json"), "ept", "ept")
    out = {"valid": layer.isValid()}
    if layer.isValid():
        provider = layer.dataProvider()
        e = provider.extent()
        out["points"] = provider.pointCount()
        out["extent"] = [e.xMinimum(), e.yMinimum(), e.xMaximum(), e.yMaximum()]
        around = QgsRectangle(e.xMinimum() - 1, e.yMinimum() - 1, e.xMaximum() + 1, e.yMaximum() + 1)
        pts = provider.identify(0.0, QgsGeometry.fromRect(around), QgsDoubleRange(), 10 ** 9)
        out["read"] = len(pts)
        if pts:
            out["min"] = [min(p[a] for p in pts) for a in "XYZ"]
            out["max"] = [max(p[a] for p in pts) for a in "XYZ"]
            out["attributes"] = sorted(pts[0].keys())
    print(json.dumps(out), flush=True)
    # QGIS 3.22 can crash in its exit handlers; the answer is already printed.
    os._exit(0)


if __name__ == "__main__":
    main(sys.argv[1])
