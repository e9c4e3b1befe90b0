"""Runs the real `traverse` binary the way a user would and checks exit codes and messages."""
import os
import subprocess
import sys
import random
import tempfile

exe = sys.argv[1]
data = os.environ["TRAVERSE_SHARED_DATA"]
failures = 0


def check(args, code, needle, stream="err"):
    global failures
    p = subprocess.run([exe] + args, capture_output=True, text=True, timeout=120)
    text = p.stderr if stream == "err" else p.stdout
    ok = p.returncode == code and needle in text
    print(("ok  " if ok else "FAIL"), args, "->", p.returncode, repr(text.strip()[:160]))
    failures += 0 if ok else 1


check(["--help"], 0, "Commands:", "out")
check(["--version"], 0, "traverse ", "out")
check(["nosuchcommand"], 2, "unknown command")
check(["info"], 2, "give at least one FILE")
check(["info", "/no/such.bag"], 1, "no such file")
check(["convert", "a", "b", "--bogus"], 2, "unknown flag")
check(["info", os.path.join(data, "rosbag/imu_stationary_serpent.bag")], 0, "/imu", "out")
with tempfile.TemporaryDirectory() as d:
    garbage = os.path.join(d, "garbage.bag")
    with open(os.path.join(data, "rosbag/turtlesim_uncompressed_rosbagjs.bag"), "rb") as f:
        b = bytearray(f.read())
    mid = len(b) // 2
    b[mid:mid + 5000] = random.Random(7).randbytes(5000)
    with open(garbage, "wb") as f:
        f.write(b)
    check(["bag", "reindex", garbage, "--out", os.path.join(d, "fixed.bag")], 0,
          "damaged messages were skipped")
    check(["info", os.path.join(d, "fixed.bag")], 0, "/turtle1/pose", "out")
    check(["convert", os.path.join(data, "pointcloud/las/simple.laz"), os.path.join(d, "x.ply")],
          1, "LAZ-compressed")
    check(["slam", os.path.join(data, "rosbag/psenscan_laserscan_pilz.bag"), "--profile",
           "rover-2d", "--rig", os.path.join(d, "missing.json"), "--out", os.path.join(d, "out")],
          1, "missing.json does not exist")
passed = 11 - failures
print(f"{passed} passed, {failures} failed")
sys.exit(1 if failures else 0)
