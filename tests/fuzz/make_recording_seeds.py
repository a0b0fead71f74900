#!/usr/bin/python3
"""Writes the seed corpus of the binary recording fuzz targets (tests/fuzz/corpus/aedat4/ and
tests/fuzz/corpus/rosbag/): a few small files each, deterministic (same bytes on every run).

  python3 tests/fuzz/make_recording_seeds.py [SHARED_DATA]   (default $GPEIO_SHARED_DATA)

AEDAT4: the DAVIS346 fixture's header (its stream XML; compression and data table position
rewritten) and its first IMU packet, plus a hand-built 24-event packet and a 4x3 frame, once
per compression (none, lz4, zstd: the `lz4` / `zstd` command-line tools compress). ROS1 bag:
written here in format 2.0 (no ROS needed), one topic of each type the reader decodes, with an
uncompressed and a bz2 chunk. reject_* files are cut or damaged copies.
"""
import bz2
import os
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def run_tool(args, data):
    return subprocess.run(args, input=data, stdout=subprocess.PIPE, check=True).stdout


# ---------------------------------------------------------------- AEDAT4
def flatbuffer_events(events):
    """EventPacket 'EVTS', size-prefixed: root table with slot 0 = vector of 16-byte events."""
    body = struct.pack("<I", 16) + b"EVTS"
    body += struct.pack("<HHH", 6, 8, 4) + b"\0\0"          # vtable at 8: one field at +4
    body += struct.pack("<iI", 8, 4)                         # table at 16: vtable 8 back; vector at 24
    body += struct.pack("<I", len(events))
    for t_us, x, y, on in events:
        body += struct.pack("<qhhB3x", t_us, x, y, on)
    return struct.pack("<I", len(body)) + body


def flatbuffer_frame(t_us, w, h, pixels):
    """Frame 'FRME', size-prefixed: int64 slots 0-4, int8 format 5, int16 sizes 6-9, [ubyte] 10."""
    nf = 11
    vt = struct.pack("<HH", 4 + 2 * nf, 0)  # table size patched below
    # Table layout after the soffset: 5 int64 (40 bytes), 4 int16 (8), int8 (1), pad 3, uoffset (4).
    offs = [4 + 8 * k for k in range(5)] + [4 + 40 + 8] + [4 + 40 + 2 * k for k in range(4)] + [4 + 40 + 12]
    table_size = 4 + 40 + 8 + 1 + 3 + 4
    vt = struct.pack("<HH", 4 + 2 * nf, table_size) + b"".join(struct.pack("<H", o) for o in offs)
    vt_pos = 8
    table_pos = vt_pos + len(vt)
    table_pos += (-table_pos) % 8
    body = bytearray(struct.pack("<I", table_pos) + b"FRME" + vt)
    body += b"\0" * (table_pos - len(body))
    body += struct.pack("<i", table_pos - vt_pos)
    body += struct.pack("<5q", t_us, t_us, t_us + 1000, t_us, t_us + 1000)
    body += struct.pack("<4h", w, h, 0, 0)
    body += struct.pack("<b3x", 0)
    field = len(body)
    vec = field + 4
    body += struct.pack("<I", vec - field)
    body += struct.pack("<I", len(pixels)) + bytes(pixels)
    body += b"\0" * ((-len(body)) % 4)
    return struct.pack("<I", len(body)) + bytes(body)


def aedat4_seeds(fixture):
    b = open(fixture, "rb").read()
    magic, hsize = b[:14], struct.unpack_from("<i", b, 14)[0]
    header = bytearray(b[18:18 + hsize])
    root = struct.unpack_from("<I", header, 0)[0]
    vt = root - struct.unpack_from("<i", header, root)[0]
    slot = [struct.unpack_from("<H", header, vt + 4 + 2 * i)[0] for i in range(3)]
    # First IMU packet (stream 2), lz4 as recorded.
    pos, imu_lz4 = 18 + hsize, None
    while imu_lz4 is None:
        sid, size = struct.unpack_from("<ii", b, pos)
        if sid == 2:
            imu_lz4 = b[pos + 8:pos + 8 + size]
        pos += 8 + size
    imu_raw = run_tool(["lz4", "-d", "-c"], imu_lz4)
    t_us = 1633953690976000
    events = [(t_us + 3 * i, (37 * i) % 346, (11 * i) % 260, (i * 7) % 3 == 0) for i in range(24)]
    evts = flatbuffer_events(events)
    frame = flatbuffer_frame(t_us + 40, 4, 3, [(17 * i) % 256 for i in range(12)])

    out = {}
    for name, code, compress in (("none", 0, None), ("lz4", 1, ["lz4", "-c", "-q"]),
                                 ("zstd", 3, ["zstd", "-c", "-q", "--no-check"])):
        h = bytearray(header)
        struct.pack_into("<i", h, root + slot[0], code)
        struct.pack_into("<q", h, root + slot[1], -1)  # no data table: the packets run to the end
        imu = imu_lz4 if code == 1 else imu_raw
        if code == 3:
            imu = run_tool(compress, imu_raw)
        pk = lambda data: data if compress is None else run_tool(compress, data)
        f = magic + struct.pack("<i", len(h)) + bytes(h)
        for sid, data in ((2, imu), (0, pk(evts)), (1, pk(frame))):
            f += struct.pack("<ii", sid, len(data)) + data
        out[f"valid_{name}.aedat4"] = f
    none = out["valid_none.aedat4"]
    out["reject_cut_packet.aedat4"] = none[:len(none) - 5]
    damaged = bytearray(out["valid_lz4.aedat4"])
    damaged[18 + hsize + 8 + 20] ^= 0x5A  # inside the lz4 IMU packet
    out["reject_lz4_damaged.aedat4"] = bytes(damaged)
    return out


# ---------------------------------------------------------------- ROS1 bag
def field(name, value):
    kv = name.encode() + b"=" + value
    return struct.pack("<I", len(kv)) + kv


def record(fields, data):
    h = b"".join(field(k, v) for k, v in fields)
    return struct.pack("<I", len(h)) + h + struct.pack("<I", len(data)) + data


def u32(v):
    return struct.pack("<I", v)


def rostime(ns):
    return struct.pack("<II", ns // 10**9, ns % 10**9)


def ros_string(s):
    return u32(len(s)) + s


def ros_header(seq, ns):
    return u32(seq) + rostime(ns) + ros_string(b"cam")


def doubles(*v):
    return struct.pack("<%dd" % len(v), *v)


TOPICS = [  # topic, type, md5 (the definitions io_rosbag.cpp decodes)
    (b"/dvs/events", b"dvs_msgs/EventArray", b"5e8beee5a6c107e504c2e78903c224b8"),
    (b"/dvs/imu", b"sensor_msgs/Imu", b"6a62c6daae103f4ff57a132d6f95cec2"),
    (b"/dvs/image_raw", b"sensor_msgs/Image", b"060021388200f6f0f447d0fcd9c64743"),
    (b"/dvs/camera_info", b"sensor_msgs/CameraInfo", b"c9a58c1b0b154e0e6da7578cb991d214"),
    (b"/pose", b"geometry_msgs/PoseStamped", b"d3812c3cbc69362b77dc0b19b345f8f5"),
]


def bag_messages():
    t0 = 1633953690976000000
    msgs = []  # (conn, t_ns, bytes)
    for k in range(2):
        n = 12
        ev = b"".join(struct.pack("<HH", (37 * i) % 346, (11 * i) % 260) + rostime(t0 + 10**6 * k + 3000 * i) +
                      bytes([i % 2]) for i in range(n))
        msgs.append((0, t0 + 10**6 * k, ros_header(k, t0 + 10**6 * k) + u32(260) + u32(346) + u32(n) + ev))
    for k in range(3):
        t = t0 + 10**6 * k + 500
        m = ros_header(k, t) + doubles(0, 0, 0, 1) + doubles(*[0] * 9) + doubles(0.1, 0.03, -0.02) + \
            doubles(*[0] * 9) + doubles(-0.59, -9.68, -1.03) + doubles(*[0] * 9)
        msgs.append((1, t, m))
    img = bytes((17 * i) % 256 for i in range(4 * 3))
    msgs.append((2, t0 + 700, ros_header(0, t0 + 700) + u32(3) + u32(4) + ros_string(b"mono8") + b"\0" + u32(4) +
                 ros_string(img)))
    info = ros_header(0, t0 + 800) + u32(260) + u32(346) + ros_string(b"plumb_bob") + u32(5) + \
        doubles(-0.36, 0.15, 0, 0, 0) + doubles(200, 0, 173, 0, 200, 130, 0, 0, 1) + \
        doubles(1, 0, 0, 0, 1, 0, 0, 0, 1) + doubles(200, 0, 173, 0, 0, 200, 130, 0, 0, 0, 1, 0) + \
        u32(0) + u32(0) + u32(0) * 4 + b"\0"
    msgs.append((3, t0 + 800, info))
    for k in range(2):
        t = t0 + 10**6 * k + 900
        msgs.append((4, t, ros_header(k, t) + doubles(0.1 * k, 0, 1) + doubles(0, 0, 0, 1)))
    msgs.sort(key=lambda m: m[1])
    return msgs


def connection(conn):
    topic, typ, md5 = TOPICS[conn]
    data = field("topic", topic) + field("type", typ) + field("md5sum", md5) + field("message_definition", b"")
    return record([("op", b"\x07"), ("conn", u32(conn)), ("topic", topic)], data)


def write_bag(compression):
    msgs = bag_messages()
    chunk, offsets = b"", {}
    for c in range(len(TOPICS)):
        chunk += connection(c)
    for conn, t, data in msgs:
        offsets.setdefault(conn, []).append((t, len(chunk)))
        chunk += record([("op", b"\x02"), ("conn", u32(conn)), ("time", rostime(t))], data)
    stored = bz2.compress(chunk, 9) if compression == b"bz2" else chunk
    chunk_rec = record([("op", b"\x05"), ("compression", compression), ("size", u32(len(chunk)))], stored)
    index = b"".join(record([("op", b"\x04"), ("ver", u32(1)), ("conn", u32(c)), ("count", u32(len(v)))],
                            b"".join(rostime(t) + u32(o) for t, o in v)) for c, v in sorted(offsets.items()))
    magic = b"#ROSBAG V2.0\n"

    def bag_header(index_pos):
        return record([("op", b"\x03"), ("index_pos", struct.pack("<Q", index_pos)),
                       ("conn_count", u32(len(TOPICS))), ("chunk_count", u32(1))], b"")

    chunk_pos = len(magic) + len(bag_header(0))
    index_pos = chunk_pos + len(chunk_rec) + len(index)
    tail = b"".join(connection(c) for c in range(len(TOPICS)))
    tail += record([("op", b"\x06"), ("ver", u32(1)), ("chunk_pos", struct.pack("<Q", chunk_pos)),
                    ("start_time", rostime(msgs[0][1])), ("end_time", rostime(msgs[-1][1])),
                    ("count", u32(len(offsets)))],
                   b"".join(u32(c) + u32(len(v)) for c, v in sorted(offsets.items())))
    return magic + bag_header(index_pos) + chunk_rec + index + tail


def rosbag_seeds():
    out = {"valid_none.bag": write_bag(b"none"), "valid_bz2.bag": write_bag(b"bz2")}
    b = out["valid_none.bag"]
    out["reject_cut.bag"] = b[:len(b) * 2 // 3]
    return out


def main():
    shared = sys.argv[1] if len(sys.argv) > 1 else os.environ.get("GPEIO_SHARED_DATA", "")
    fixture = os.path.join(shared, "real", "davis346_lab.aedat4")
    if not os.path.isfile(fixture):
        sys.exit(f"make_recording_seeds.py: {fixture}: missing (give the shared data folder)")
    for target, files in (("aedat4", aedat4_seeds(fixture)), ("rosbag", rosbag_seeds())):
        d = os.path.join(HERE, "corpus", target)
        os.makedirs(d, exist_ok=True)
        for name, data in sorted(files.items()):
            with open(os.path.join(d, name), "wb") as f:
                f.write(data)
            print(f"{target}/{name}: {len(data)} bytes")


if __name__ == "__main__":
    main()
