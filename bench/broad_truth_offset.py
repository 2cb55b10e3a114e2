#!/usr/bin/env python3
"""How much of a BROAD score is the timing between the IMU's samples and the optical truth.

Replays every trial in recordings/broad/ with the defaults (imutrack replay --mode M -o ...), then
scores the estimates as the benchmark does (RMS over the movement phase; 6d with the world frame
aligned to the truth at the first scored row, 9d as is), with each estimate moved forward in time
by a fraction of a sample interval (normalised linear interpolation between samples k and k+1,
exact to 1e-5 rad at these rates). Fraction 0 is the score replay prints. The tracker is not
changed: this measures the data, not a filter.

    bench/broad_truth_offset.py [--mode 6d|9d] [--fractions 0,0.25,0.5,0.75,1]

IMUTRACK names the binary (default build/apps/imutrack/imutrack). Needs numpy.
"""
import argparse
import gzip
import os
import pathlib
import subprocess
import tempfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
BROAD = ROOT / "recordings" / "broad"
BINARY = os.environ.get("IMUTRACK", str(ROOT / "build/apps/imutrack/imutrack"))


def quaternions(path, prefix="q"):
    """The w,x,y,z columns of a CSV (plain or .gz) as an n×4 array."""
    opener = gzip.open if str(path).endswith(".gz") else open
    with opener(path, "rt") as f:
        table = np.genfromtxt(f, delimiter=",", names=True)
    return np.stack([table[prefix + c] for c in "wxyz"], axis=1)


def compose(a, b):
    """Hamilton product a ⊗ b of n×4 arrays (w first)."""
    w1, x1, y1, z1 = a.T
    w2, x2, y2, z2 = b.T
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
                     w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], axis=1)


def inverse(q):
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def body_up(q):
    """The world's +z seen in the body frame: the third row of R(q) (eq. 2.4)."""
    w, x, y, z = q.T
    return np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=1)


def angle_deg(q):
    """Rotation angle of each quaternion, degrees (2·dist, eq. 2.9)."""
    return np.degrees(2 * np.arctan2(np.linalg.norm(q[:, 1:], axis=1), np.abs(q[:, 0])))


def advanced(q, fraction):
    """Each estimate moved `fraction` of the way towards the next one."""
    out = q.copy()
    nxt = q[1:] * np.sign(np.sum(q[:-1] * q[1:], axis=1))[:, None]  # same hemisphere
    out[:-1] = (1 - fraction) * q[:-1] + fraction * nxt
    return out / np.linalg.norm(out, axis=1)[:, None]


def scores(trial, mode, fractions):
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "orientation.csv"
        subprocess.run([BINARY, "replay", str(BROAD / f"{trial}.csv.gz"), "--mode", mode,
                        "-o", str(out)], check=True, capture_output=True)
        estimate = quaternions(out)
    truth = quaternions(BROAD / f"{trial}_truth.csv.gz")
    with open(BROAD / f"{trial}_movement_segments.csv") as f:
        segments = np.atleast_1d(np.genfromtxt(f, delimiter=",", names=True))
    scored = np.zeros(len(truth), dtype=bool)
    for s in segments:
        scored[int(s["start_idx"]):int(s["end_idx_excl"])] = True
    scored &= np.isfinite(truth[:, 0])
    truth = np.where(np.isfinite(truth), truth, [1.0, 0.0, 0.0, 0.0])
    first = int(np.argmax(scored))
    rows = []
    for fraction in fractions:
        q = advanced(estimate, fraction)
        if mode == "6d":  # the world frame onto the truth at the first scored row
            q = compose(np.repeat(compose(truth[first:first + 1], inverse(q[first:first + 1])),
                                  len(q), axis=0), q)
        cos = np.clip(np.sum(body_up(q) * body_up(truth), axis=1), -1, 1)
        inclination = np.degrees(np.arccos(cos))[scored]
        total = angle_deg(compose(inverse(truth), q))[scored]
        rows.append((np.sqrt(np.mean(total ** 2)), np.sqrt(np.mean(inclination ** 2))))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mode", default="6d", choices=["6d", "9d"])
    parser.add_argument("--fractions", default="0,0.25,0.5,0.75,1")
    args = parser.parse_args()
    fractions = [float(f) for f in args.fractions.split(",")]
    trials = sorted(p.name[:-len("_truth.csv.gz")] for p in BROAD.glob("*_truth.csv.gz"))
    print(f"{args.mode}, total / inclination RMS (degrees), estimates advanced by a fraction of a "
          "sample interval")
    print("| trial | " + " | ".join(f"{f:g}" for f in fractions) + " |")
    print("|---|" + "---|" * len(fractions))
    table = []
    for trial in trials:
        rows = scores(trial, args.mode, fractions)
        table.append(rows)
        print(f"| {trial} | " + " | ".join(f"{t:.3f} / {i:.3f}" for t, i in rows) + " |")
    mean = np.mean(np.array(table), axis=0)
    print(f"| mean of {len(trials)} | " + " | ".join(f"{t:.3f} / {i:.3f}" for t, i in mean) + " |")


if __name__ == "__main__":
    main()
