#!/usr/bin/python3
"""Interop checks between Traverse's bag code (through bag_interop_tool) and Debian's
python3-rosbag. Usage: interop_driver.py CASE TOOL WORKDIR [ARGS]. Exit 0 on success; on
failure prints what differs. Must run with /usr/bin/python3 (the Debian python)."""
import json, math, os, shutil, subprocess, sys, zlib

import genpy
import geometry_msgs.msg
import rosbag
import nav_msgs.msg
import sensor_msgs.msg
import std_msgs.msg
import tf2_msgs.msg


def tool(*args):
    out = subprocess.run([TOOL] + list(args), check=True, capture_output=True, text=True)
    return out.stdout


def py_dump(path):
    with rosbag.Bag(path) as bag:
        info = bag.get_type_and_topic_info()
        topics = {t: {"type": v.msg_type, "md5": info.msg_types[v.msg_type], "count": v.message_count}
                  for t, v in info.topics.items()}
        msgs = [[topic, t.secs, t.nsecs, len(m[1]), zlib.crc32(m[1])]
                for topic, m, t in bag.read_messages(raw=True)]
    return {"topics": topics, "messages": msgs}


def compare(name, ours, theirs):
    ok = True
    if ours["topics"] != theirs["topics"]:
        print(name, "topics differ:\n traverse", ours["topics"], "\n rosbag  ", theirs["topics"])
        ok = False
    if ours["messages"] != theirs["messages"]:
        n = min(len(ours["messages"]), len(theirs["messages"]))
        first = next((i for i in range(n) if ours["messages"][i] != theirs["messages"][i]), n)
        print(name, "messages differ: %d vs %d, first difference at %d" %
              (len(ours["messages"]), len(theirs["messages"]), first))
        ok = False
    else:
        print(name, "ok:", len(ours["messages"]), "messages on", len(ours["topics"]), "topics")
    return ok


class RawType:
    """Stands in for a genpy class when writing raw messages of an uninstalled package."""
    _type = "velodyne_msgs/VelodyneScan"
    _md5sum = "50804fc9533a0e579e6322c04ae70566"
    _full_text = None  # set from bag_interop_tool's definition (genmsg needs the full text)
    _has_header = True


def header(seq, t):
    return std_msgs.msg.Header(seq=seq, stamp=t, frame_id="sensor")


def rosbag_writes_traverse_reads():
    ok = True
    RawType._full_text = json.loads(tool("types"))["VelodyneScan"][2]
    for comp in ("none", "bz2", "lz4"):
        path = os.path.join(WORK, "py_%s.bag" % comp)
        with rosbag.Bag(path, "w", compression=comp, chunk_threshold=200 * 1024) as bag:
            t0 = genpy.Time(1600000000, 5)
            bag.write("/tf_static", tf_static(t0), t0)
            for i in range(400):
                t = t0 + genpy.Duration(0, i * 5000000)
                imu = sensor_msgs.msg.Imu(header=header(i, t))
                imu.linear_acceleration.z = -9.81 + 1e-3 * i
                bag.write("/imu", imu, t)
                if i % 4 == 0:
                    scan = sensor_msgs.msg.LaserScan(header=header(i, t), angle_min=-1.0, angle_max=1.0,
                                                     angle_increment=0.01, range_min=0.1, range_max=30.0,
                                                     ranges=[1.0 + 0.001 * k for k in range(200)])
                    bag.write("/scan", scan, t)
                if i % 10 == 0:
                    n = 500
                    fields = [sensor_msgs.msg.PointField(name=c, offset=4 * k, datatype=7, count=1)
                              for k, c in enumerate("xyz")]
                    data = bytes((k * 7 + i) % 256 for k in range(12 * n))
                    pc = sensor_msgs.msg.PointCloud2(header=header(i, t), height=1, width=n,
                                                     fields=fields, is_bigendian=False, point_step=12,
                                                     row_step=12 * n, data=data, is_dense=True)
                    bag.write("/points", pc, t)
                    img = sensor_msgs.msg.Image(header=header(i, t), height=8, width=8, encoding="mono8",
                                                step=8, data=bytes(range(64)))
                    bag.write("/image", img, t)
                    odom = nav_msgs.msg.Odometry(header=header(i, t), child_frame_id="base")
                    odom.pose.pose.position.x = 0.1 * i
                    bag.write("/odom", odom, t)
                    raw = header_bytes(i, t) + (0).to_bytes(4, "little")
                    bag.write("/velodyne_packets", (RawType._type, raw, RawType._md5sum, None, RawType),
                              t, raw=True)
        ours = json.loads(tool("dump", path))
        ok &= compare("rosbag(%s) -> traverse" % comp, ours, py_dump(path))
        want = [["base_link", "laser_vertical", [0.12, 0.01, -0.07], [0.0, -0.6, 0.0, 0.8]]]
        if json.loads(tool("tf", path)) != want:
            print("traverse decoded /tf_static as", tool("tf", path))
            ok = False
        # Decoded values survive (the C++ side decodes every message in its own unit tests;
        # here we check the bytes are what genpy serialised).
    return ok


def tf_static(t):
    tr = geometry_msgs.msg.TransformStamped(header=std_msgs.msg.Header(stamp=t, frame_id="base_link"),
                                            child_frame_id="laser_vertical")
    tr.transform.translation = geometry_msgs.msg.Vector3(0.12, 0.01, -0.07)
    tr.transform.rotation = geometry_msgs.msg.Quaternion(0.0, -0.6, 0.0, 0.8)
    return tf2_msgs.msg.TFMessage(transforms=[tr])


def header_bytes(seq, t):
    import io
    buf = io.BytesIO()
    header(seq, t).serialize(buf)
    return buf.getvalue()


def traverse_writes_rosbag_reads():
    ok = True
    types = {"/points": sensor_msgs.msg.PointCloud2, "/imu": sensor_msgs.msg.Imu,
             "/camera/image_raw": sensor_msgs.msg.Image, "/scan": sensor_msgs.msg.LaserScan,
             "/odom": nav_msgs.msg.Odometry, "/tf_static": tf2_msgs.msg.TFMessage}
    for comp in ("none", "bz2", "lz4"):
        path = os.path.join(WORK, "traverse_%s.bag" % comp)
        tool("write", path, comp)
        theirs = py_dump(path)
        ok &= compare("traverse(%s) -> rosbag" % comp, json.loads(tool("dump", path)), theirs)
        with rosbag.Bag(path) as bag:
            if bag.get_compression_info().compression != comp:
                print("compression reported by rosbag:", bag.get_compression_info())
                ok = False
            n = 0
            for topic, msg, t in bag.read_messages(topics=list(types)):
                if msg._type != types[topic]._type:
                    print(topic, "deserialised as", type(msg))
                    ok = False
                n += 1
                if topic == "/imu" and abs(msg.linear_acceleration.z + 9.81) > 1e-9:
                    print("imu value wrong", msg.linear_acceleration)
                    ok = False
                if topic == "/points" and (msg.width != 2000 or msg.point_step != 22):
                    print("cloud layout wrong", msg.width, msg.point_step)
                    ok = False
                if topic == "/tf_static":
                    ok &= check_tf_static(msg, t, bag)
                elif msg.header.stamp != t:
                    print("header stamp differs from record time on", topic)
                    ok = False
            print("traverse(%s): rosbag deserialised %d messages with genpy" % (comp, n))
    return ok


def check_tf_static(msg, t, bag):
    """The latched /tf_static message bag_interop_tool writes: two base_link children."""
    latched = [c.header.get("latching") for c in bag._connections.values()
               if c.topic == "/tf_static"]
    got = [(x.header.frame_id, x.child_frame_id, x.transform.translation.z,
            round(x.transform.rotation.y, 6), x.header.stamp == t) for x in msg.transforms]
    want = [("base_link", "laser_vertical", -0.05, -0.707107, True),
            ("base_link", "laser_horizontal", 0.0, 0.0, True)]
    if got != want or latched not in (["1"], [b"1"]):
        print("/tf_static read back as", got, "latching", latched)
        return False
    return True


def info_matches_rosbag(folder):
    ok = True
    cwd = os.getcwd()
    os.chdir(folder)
    try:
        for name in sorted(os.listdir(".")):
            if not name.endswith(".bag"):
                continue
            theirs = str(rosbag.Bag(name))
            ours = tool("info", name).rstrip("\n")
            if ours != theirs:
                ok = False
                print("%s: formatBagInfo differs from rosbag info" % name)
                for a, b in zip(ours.splitlines(), theirs.splitlines()):
                    if a != b:
                        print("  traverse: %r\n  rosbag:   %r" % (a, b))
            else:
                print(name, "info identical (%d lines)" % len(ours.splitlines()))
    finally:
        os.chdir(cwd)
    return ok


def reindex_truncated(bag):
    cut = os.path.join(WORK, "cut.bag")
    data = open(bag, "rb").read()
    with open(cut, "wb") as f:
        f.write(data[: len(data) * 7 // 10])
    try:
        rosbag.Bag(cut)
        print("rosbag unexpectedly opened the cut bag")
    except Exception as e:  # rosbag refuses the unindexed bag
        print("rosbag on the cut bag:", type(e).__name__, e)
    before = json.loads(tool("dump", cut))
    fixed = os.path.join(WORK, "fixed.bag")
    tool("reindex", cut, fixed)
    theirs = py_dump(fixed)
    full = py_dump(bag)
    ok = compare("reindexed -> rosbag", before, theirs)
    if not (0 < len(theirs["messages"]) < len(full["messages"])):
        print("unexpected message count", len(theirs["messages"]), "of", len(full["messages"]))
        ok = False
    prefix = [m for m in full["messages"] if m in theirs["messages"]]
    if prefix != theirs["messages"]:
        print("recovered messages are not messages of the original bag")
        ok = False
    return ok


def definitions_match_genpy():
    ours = json.loads(tool("types"))
    ok = True
    classes = {"PointCloud2": sensor_msgs.msg.PointCloud2, "LaserScan": sensor_msgs.msg.LaserScan,
               "Image": sensor_msgs.msg.Image, "CompressedImage": sensor_msgs.msg.CompressedImage,
               "Imu": sensor_msgs.msg.Imu, "Odometry": nav_msgs.msg.Odometry,
               "TFMessage": tf2_msgs.msg.TFMessage}
    for name, cls in classes.items():
        if ours[name] != [cls._type, cls._md5sum, cls._full_text]:
            print(name, "differs from genpy")
            ok = False
    if ours["VelodyneScan"][1] != "50804fc9533a0e579e6322c04ae70566":
        print("VelodyneScan md5 wrong")
        ok = False
    print("type infos checked:", len(ours))
    return ok


if __name__ == "__main__":
    case, TOOL, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    sys.exit(0 if globals()[case](*sys.argv[4:]) else 1)
