#!/usr/bin/env python3
"""scripts/openxr-calibrate: pairs made with a known world_from_stage (and 1 mm of noise) give
it back, as the layer's config table, within the noise."""
import math
import os
import random
import subprocess
import sys
import tempfile

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "openxr-calibrate")


def rotate(q, p):
    w, x, y, z = q
    ux = (y * p[2] - z * p[1], z * p[0] - x * p[2], x * p[1] - y * p[0])
    uux = (y * ux[2] - z * ux[1], z * ux[0] - x * ux[2], x * ux[1] - y * ux[0])
    return [p[i] + 2.0 * w * ux[i] + 2.0 * uux[i] for i in range(3)]


def main():
    random.seed(7)
    axis = [0.3, 1.0, -0.4]
    n = math.sqrt(sum(a * a for a in axis))
    angle = 2.2
    q = [math.cos(angle / 2)] + [math.sin(angle / 2) * a / n for a in axis]
    t = [0.4, -1.1, 2.5]
    with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
        f.write("# stage xyz, world xyz\n")
        for _ in range(8):
            s = [random.uniform(-0.5, 0.5), random.uniform(0.8, 1.6), random.uniform(-0.5, 0.5)]
            w = [c + t[i] + random.gauss(0, 0.001) for i, c in enumerate(rotate(q, s))]
            f.write(",".join("%.6f" % v for v in s + w) + "\n")
        path = f.name
    out = subprocess.run([sys.executable, SCRIPT, path], capture_output=True, text=True)
    os.unlink(path)
    if out.returncode != 0:
        print(out.stderr)
        return 1
    lines = out.stdout.splitlines()
    assert lines[0] == "[world_from_stage]", out.stdout
    position = eval(lines[1].split("=")[1])
    x, y, z, w = eval(lines[2].split("=")[1])
    errors = [abs(position[i] - t[i]) for i in range(3)]
    dot = abs(w * q[0] + x * q[1] + y * q[2] + z * q[3])
    angle_error = 2 * math.acos(min(1.0, dot))
    print("position error %.2f mm, angle error %.3f deg" % (max(errors) * 1000,
                                                          math.degrees(angle_error)))
    if max(errors) > 0.003 or math.degrees(angle_error) > 0.5:
        print(out.stdout)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
