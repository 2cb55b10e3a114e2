#!/usr/bin/python3
"""Writes one sample log three ways for the tests: as a CSV, as ROS 1 bags (Debian's
python3-rosbag and python3-sensor-msgs, not imutrack's code) and as ROS 2 MCAP files (CDR
messages and MCAP records packed here by the specification, chunks compressed with
python3-zstandard and python3-lz4).

  make_robotics_logs.py SAMPLE_LOG ROWS OUT_DIR [--zero-stamps | --stamps-back-at K]
                        [--orientation TRUTH_LOG]

ROWS beyond the log's own repeat it, its times continued. --zero-stamps leaves the bags' header
stamps zero; --stamps-back-at K sets them 1 s back from the K-th sample on (0-based), as a device
clock stepped back would. The receive times are the true stamps 0.25 ms late either way, and the
MCAP files keep the true stamps.

The MCAP files log_C.mcap and log_C_nosummary.mcap (C: none, zstd, lz4) have every CRC (the data
section's, each chunk's, the summary's) and no statistics; log_C_chunkcrc.mcap has what the mcap
C++ writer (rosbag2's) writes by default: each chunk's CRC, none of the data section, and
statistics in its summary.

With --orientation, each Imu message carries the truth log's row of its time as its own
orientation (a nan row as none, REP 145), and truth.csv is that truth on the CSV's times.

The CSV's times are the bag's stamps as imutrack reads them, (stamp - first stamp) / 1e9 in
double, and its magnetometer the messages' tesla times 1e6: the same doubles both ways.
"""
import gzip
import struct
import sys
import zlib

START_NS = 1_700_000_000 * 10**9  # 2023-11-14T22:13:20Z


def read_samples(path, rows):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        lines = [l for l in f if not l.startswith("#")]
    header = lines[0].strip().split(",")
    first = [dict(zip(header, map(float, l.strip().split(",")))) for l in lines[1 : rows + 1]]
    # ROWS beyond the log's own repeat it, its times continued at its mean interval.
    out, span = list(first), first[-1]["t_s"] - first[0]["t_s"]
    step = span / (len(first) - 1) if len(first) > 1 else 0.0
    while len(out) < rows:
        shift = (len(out) // len(first)) * (span + step)
        out.append(dict(first[len(out) % len(first)], t_s=first[len(out) % len(first)]["t_s"] + shift))
    return out


def read_truth(path, rows):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        lines = [l for l in f if not l.startswith("#")][1 : rows + 1]
    return [tuple(map(float, l.strip().split(",")[1:5])) for l in lines]  # w, x, y, z


def has(q):
    return q is not None and q[0] == q[0]  # not nan


def stamps(samples):
    return [START_NS + round(s["t_s"] * 1e9) for s in samples]


def write_csv(path, samples, ns):
    with open(path, "w") as f:
        f.write("t_s,gx,gy,gz,ax,ay,az,mx,my,mz\n")
        for s, t in zip(samples, ns):
            mag = [repr((s[k] * 1e-6) * 1e6) for k in ("mx", "my", "mz")]
            f.write(",".join([repr((t - ns[0]) / 1e9)] +
                             [repr(s[k]) for k in ("gx", "gy", "gz", "ax", "ay", "az")] + mag) + "\n")


def write_truth(path, truth, ns):
    with open(path, "w") as f:
        f.write("t_s,qw,qx,qy,qz\n")
        for q, t in zip(truth, ns):
            f.write(",".join([repr((t - ns[0]) / 1e9)] + [repr(v) for v in q]) + "\n")


def write_bags(out_dir, samples, ns, zero_stamps, back_at, truth):
    import rosbag
    import rospy
    from sensor_msgs.msg import Imu, MagneticField

    for compression in ("none", "bz2", "lz4"):
        with rosbag.Bag(f"{out_dir}/log_{compression}.bag", "w", compression=compression) as bag:
            for k, (s, t) in enumerate(zip(samples, ns)):
                shown = t - 10**9 if back_at is not None and k >= back_at else t
                stamp = rospy.Time(0) if zero_stamps else rospy.Time(shown // 10**9, shown % 10**9)
                received = rospy.Time((t + 250_000) // 10**9, (t + 250_000) % 10**9)
                imu = Imu()
                imu.header.stamp = stamp
                imu.header.frame_id = "imu_link"
                q = truth[k] if truth else None
                if has(q):
                    o = imu.orientation
                    o.w, o.x, o.y, o.z = q
                else:
                    imu.orientation_covariance[0] = -1.0
                imu.angular_velocity.x, imu.angular_velocity.y, imu.angular_velocity.z = (
                    s["gx"], s["gy"], s["gz"])
                a = imu.linear_acceleration
                a.x, a.y, a.z = s["ax"], s["ay"], s["az"]
                bag.write("/imu/data", imu, t=received)
                mag = MagneticField()
                mag.header.stamp = stamp
                mag.header.frame_id = "imu_link"
                m = mag.magnetic_field
                m.x, m.y, m.z = s["mx"] * 1e-6, s["my"] * 1e-6, s["mz"] * 1e-6
                bag.write("/imu/mag", mag, t=received)
            # A topic imutrack does not read, to be listed and passed over.
            from std_msgs.msg import String
            bag.write("/notes", String(data="rest then motion"), t=received)


# CDR (little-endian, encapsulation 00 01): each number aligned to its size from the start of
# the message after the 4-byte encapsulation header.
class Cdr:
    def __init__(self):
        self.b = bytearray()

    def align(self, n):
        self.b += b"\0" * ((-len(self.b)) % n)

    def u32(self, v):
        self.align(4)
        self.b += struct.pack("<I", v)

    def i32(self, v):
        self.align(4)
        self.b += struct.pack("<i", v)

    def f64(self, *vs):
        for v in vs:
            self.align(8)
            self.b += struct.pack("<d", v)

    def string(self, s):
        data = s.encode() + b"\0"
        self.u32(len(data))
        self.b += data

    def header(self, t):
        self.i32(t // 10**9)
        self.u32(t % 10**9)
        self.string("imu_link")

    def bytes(self):
        return b"\x00\x01\x00\x00" + bytes(self.b)


def cdr_imu(s, t, q):
    c = Cdr()
    c.header(t)
    if has(q):
        c.f64(q[1], q[2], q[3], q[0])  # orientation x, y, z, w
        c.f64(*[0.0] * 9)
    else:
        c.f64(0, 0, 0, 1)
        c.f64(-1.0, *[0.0] * 8)  # none (REP 145)
    c.f64(s["gx"], s["gy"], s["gz"])
    c.f64(*[0.0] * 9)
    c.f64(s["ax"], s["ay"], s["az"])
    c.f64(*[0.0] * 9)
    return c.bytes()


def cdr_mag(s, t):
    c = Cdr()
    c.header(t)
    c.f64(s["mx"] * 1e-6, s["my"] * 1e-6, s["mz"] * 1e-6)
    c.f64(*[0.0] * 9)
    return c.bytes()


def record(opcode, body):
    return struct.pack("<BQ", opcode, len(body)) + body


def string(s):
    b = s.encode()
    return struct.pack("<I", len(b)) + b


def write_mcap(path, samples, ns, compression, summary, truth, chunk_crcs_only=False):
    magic = b"\x89MCAP0\r\n"
    schemas = [(1, "sensor_msgs/msg/Imu"), (2, "sensor_msgs/msg/MagneticField")]
    channels = [(1, 1, "/imu/data"), (2, 2, "/imu/mag")]
    out = bytearray(magic + record(0x01, string("ros2") + string("make_robotics_logs.py")))
    schema_records = b"".join(
        record(0x03, struct.pack("<H", i) + string(name) + string("ros2msg") + string(""))
        for i, name in schemas)
    channel_records = b"".join(
        record(0x04, struct.pack("<HH", i, s) + string(topic) + string("cdr") +
               struct.pack("<I", 0)) for i, s, topic in channels)
    chunk_indexes = []
    per_chunk = 1000
    for first in range(0, len(samples), per_chunk):
        inner = bytearray(schema_records + channel_records if first == 0 else b"")
        seq = 0
        for k in range(first, min(first + per_chunk, len(samples))):
            s, t, q = samples[k], ns[k], truth[k] if truth else None
            for channel, data in ((1, cdr_imu(s, t, q)), (2, cdr_mag(s, t))):
                seq += 1
                inner += record(0x05, struct.pack("<HIQQ", channel, seq, t + 250_000, t) + data)
        if compression == "zstd":
            import zstandard
            packed = zstandard.ZstdCompressor().compress(bytes(inner))
        elif compression == "lz4":
            import lz4.frame
            packed = lz4.frame.compress(bytes(inner))
        else:
            packed = bytes(inner)
        start, end = ns[first], ns[min(first + per_chunk, len(ns)) - 1]
        offset = len(out)
        out += record(0x06, struct.pack("<QQQI", start, end, len(inner), zlib.crc32(inner)) +
                      string(compression) + struct.pack("<Q", len(packed)) + packed)
        chunk_indexes.append((start, end, offset, len(out) - offset, compression, len(packed),
                              len(inner)))
    out += record(0x0F, struct.pack("<I", 0 if chunk_crcs_only else zlib.crc32(out)))
    summary_start = len(out) if summary else 0
    if summary:
        out += schema_records + channel_records
        if chunk_crcs_only:  # statistics, with each channel's count
            counts = struct.pack("<HQHQ", 1, len(samples), 2, len(samples))
            out += record(0x0B, struct.pack("<QHIIIIQQ", 2 * len(samples), 2, 2, 0, 0,
                                            len(chunk_indexes), ns[0] + 250_000,
                                            ns[-1] + 250_000) +
                          struct.pack("<I", len(counts)) + counts)
        for start, end, offset, length, comp, packed, inner in chunk_indexes:
            out += record(0x08, struct.pack("<QQQQ", start, end, offset, length) +
                          struct.pack("<I", 0) + struct.pack("<Q", 0) + string(comp) +
                          struct.pack("<QQ", packed, inner))
    footer_start = len(out)
    footer = struct.pack("<BQQQ", 0x02, 20, summary_start, 0)
    crc = zlib.crc32(bytes(out[summary_start or footer_start :]) + footer)
    out += footer + struct.pack("<I", crc) + magic
    with open(path, "wb") as f:
        f.write(out)


def main():
    log, rows, out_dir = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    zero_stamps = "--zero-stamps" in sys.argv
    back_at = None
    if "--stamps-back-at" in sys.argv:
        back_at = int(sys.argv[sys.argv.index("--stamps-back-at") + 1])
    truth = None
    if "--orientation" in sys.argv:
        truth = read_truth(sys.argv[sys.argv.index("--orientation") + 1], rows)
    samples = read_samples(log, rows)
    ns = stamps(samples)
    write_csv(f"{out_dir}/log.csv", samples, ns)
    if truth:
        write_truth(f"{out_dir}/truth.csv", truth, ns)
    write_bags(out_dir, samples, ns, zero_stamps, back_at, truth)
    for compression in ("", "zstd", "lz4"):
        for summary in (True, False):
            name = f"log_{compression or 'none'}{'' if summary else '_nosummary'}.mcap"
            write_mcap(f"{out_dir}/{name}", samples, ns, compression, summary, truth)
        write_mcap(f"{out_dir}/log_{compression or 'none'}_chunkcrc.mcap", samples, ns,
                   compression, True, truth, chunk_crcs_only=True)


if __name__ == "__main__":
    main()
