#!/usr/bin/env python3
"""Writes the two synthetic head-orientation traces of tests/data/ (standard library only).

Format (components/ptru/include/mavi/ptru/head_trace.hpp): `t, qw, qx, qy, qz`, 60 Hz, 60 s, in
the ROS frame (x the line of sight, z up); the orientation is Rz(yaw) · Ry(pitch) · Rx(roll).
  head_sinusoids.csv  smooth: sums of slow sinusoids in yaw, pitch and roll.
  head_saccades.csv   quick turns: fixations of 0.4–2 s, then a minimum-jerk turn of 15–50° in
                      0.3–0.6 s (peaks up to 310°/s) to a new gaze within ±100° of the front,
                      with a small seeded tremor.
Run: python3 scripts/make_head_traces.py (deterministic: the same files every time).
"""
import math
import os
import random

RATE = 60.0
SECONDS = 60.0


def quat(yaw, pitch, roll):
    cz, sz = math.cos(yaw / 2), math.sin(yaw / 2)
    cy, sy = math.cos(pitch / 2), math.sin(pitch / 2)
    cx, sx = math.cos(roll / 2), math.sin(roll / 2)
    # qz * qy * qx
    w = cz * cy * cx + sz * sy * sx
    x = cz * cy * sx - sz * sy * cx
    y = cz * sy * cx + sz * cy * sx
    z = sz * cy * cx - cz * sy * sx
    return w, x, y, z


def write(path, header, angles):
    with open(path, "w") as f:
        f.write(header)
        n = int(SECONDS * RATE)
        for i in range(n):
            t = i / RATE
            w, x, y, z = quat(*angles(t))
            f.write(f"{t:.4f},{w:.9f},{x:.9f},{y:.9f},{z:.9f}\n")


def sinusoids(t):
    d = math.radians
    yaw = d(40) * math.sin(2 * math.pi * 0.25 * t) + d(10) * math.sin(2 * math.pi * 0.7 * t + 0.5)
    pitch = d(15) * math.sin(2 * math.pi * 0.18 * t + 1.0)
    roll = d(5) * math.sin(2 * math.pi * 0.3 * t)
    return yaw, pitch, roll


def saccades_function():
    rng = random.Random(7)
    segments = []  # (t_start, duration, from, to) per turn
    t, gaze = 0.0, (0.0, 0.0)
    while t < SECONDS:
        t += rng.uniform(0.4, 2.0)  # fixation
        size = math.radians(rng.uniform(15, 50))
        direction = rng.uniform(0, 2 * math.pi)
        yaw = gaze[0] + size * math.cos(direction)
        if abs(yaw) > math.radians(100):  # turn back towards the front: the PTRU pans ±160°
            yaw = gaze[0] - size * math.cos(direction)
        to = (yaw, max(-0.5, min(0.5, gaze[1] + 0.4 * size * math.sin(direction))))
        duration = rng.uniform(0.3, 0.6)
        segments.append((t, duration, gaze, to))
        gaze, t = to, t + duration
    tremor = [(rng.uniform(0.5, 3.0), rng.uniform(0, 2 * math.pi)) for _ in range(3)]

    def angles(t):
        yaw, pitch = 0.0, 0.0
        for start, duration, a, b in segments:
            if t < start:
                break
            s = min(1.0, (t - start) / duration)
            s = 10 * s**3 - 15 * s**4 + 6 * s**5  # minimum jerk
            yaw, pitch = a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])
        wobble = sum(math.radians(0.15) * math.sin(2 * math.pi * f * t + p) for f, p in tremor)
        return yaw + wobble, pitch + 0.5 * wobble, 0.0

    return angles


def main():
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data")
    os.makedirs(here, exist_ok=True)
    write(os.path.join(here, "head_sinusoids.csv"),
          "# Synthetic head trace: smooth sinusoids (scripts/make_head_traces.py). t, qw, qx, qy, qz; ROS frame.\n", sinusoids)
    write(os.path.join(here, "head_saccades.csv"),
          "# Synthetic head trace: saccade-like turns (scripts/make_head_traces.py). t, qw, qx, qy, qz; ROS frame.\n",
          saccades_function())


if __name__ == "__main__":
    main()
