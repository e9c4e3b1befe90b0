#!/usr/bin/python3
"""Independent LAS reader for the tests: decodes the raw point records with numpy (no laspy)
and prints facts as key=value lines: count, world bounds, sums and the first point."""
import struct
import sys

import numpy as np


def main(path):
    data = open(path, "rb").read()
    assert data[:4] == b"LASF"
    minor = data[25]
    header_size, offset, nvlr, fmt, reclen, legacy = struct.unpack_from("<HIIBHI", data, 94)
    scale = struct.unpack_from("<3d", data, 131)
    off = struct.unpack_from("<3d", data, 155)
    count = legacy
    if minor >= 4:
        count = struct.unpack_from("<Q", data, 247)[0] or legacy
    fmt &= 0x3F
    rec = np.frombuffer(data, dtype=np.uint8, count=count * reclen, offset=offset)
    rec = rec.reshape(count, reclen)
    xyz = rec[:, 0:12].copy().view("<i4").astype(np.float64) * scale + off
    intensity = rec[:, 12:14].copy().view("<u2").ravel()
    if fmt >= 6:
        cls = rec[:, 16]
        toff, coff = 22, 30
    else:
        cls = rec[:, 15] & 0x1F
        toff, coff = 20, (20 if fmt == 2 else 28)
    print("count=%d" % count)
    for k, axis in enumerate("xyz"):
        print("min_%s=%.6f" % (axis, xyz[:, k].min()))
        print("max_%s=%.6f" % (axis, xyz[:, k].max()))
        print("first_%s=%.6f" % (axis, xyz[0, k]))
    print("intensity_sum=%d" % int(intensity.astype(np.int64).sum()))
    print("class_sum=%d" % int(cls.astype(np.int64).sum()))
    if fmt == 1 or fmt >= 3:
        t = rec[:, toff:toff + 8].copy().view("<f8").ravel()
        print("time_first=%.6f" % t[0])
        print("time_last=%.6f" % t[-1])
    if fmt in (2, 3, 5, 7, 8, 10):
        rgb = rec[:, coff:coff + 6].copy().view("<u2").reshape(count, 3)
        if rgb.max() > 255:  # 16-bit colours; 8-bit values stored as they are otherwise
            rgb = rgb >> 8
        print("red_sum=%d" % int(rgb[:, 0].astype(np.int64).sum()))
        print("blue_sum=%d" % int(rgb[:, 2].astype(np.int64).sum()))


if __name__ == "__main__":
    main(sys.argv[1])
