#!/usr/bin/env python3
"""Do handlog loggers keep up with a 1 kHz daemon in a large scene of which one object moves?
Writes a scene of N objects (sim:roll-sphere's sphere, which the hand rolls, and N - 1 static
spheres out of reach), runs handd on it and LOGGERS `handlog --every-frame` (CSV or JSON, to
files) for DURATION seconds; reports per logger the rows written, the frames the daemon said
it dropped, its CPU time (wait4) and the bytes a row.

    tests/bench/handlog_scene_keepup.py --build build/release --objects 10000 --loggers 4 \\
        --format csv --duration 10 [--all-objects]
"""

import argparse
import json
import os
import re
import socket
import subprocess
import sys
import tempfile
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start(handd, endpoint, extra):
    return subprocess.Popen([handd, "--listen", endpoint, "--rate", "1000", "--glove",
                             "sim:roll-sphere", "--tracker", "sim:roll-sphere"] + extra,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def wait_ready(handlog, endpoint):
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        if subprocess.run([handlog, "--connect", endpoint, "--count", "1", "--contents",
                           "sensors"], capture_output=True, timeout=20).returncode == 0:
            return True
        time.sleep(0.1)
    return False


def sphere_of_the_scenario(handd, handlog):
    """The roll-sphere scenario's sphere, from its Welcome (handlog's first JSON frame)."""
    endpoint = "tcp://127.0.0.1:%d" % free_port()
    d = start(handd, endpoint, [])
    try:
        if not wait_ready(handlog, endpoint):
            raise RuntimeError("handd did not start")
        line = subprocess.run([handlog, "--connect", endpoint, "--count", "1", "--contents",
                               "objects"], capture_output=True, timeout=20).stdout
        o = json.loads(line.splitlines()[0])["objects"][0]
        p = o["worldFromObject"]["position"]
        return o["id"], (p["x"], p["y"], p["z"])
    finally:
        d.terminate()
        d.wait()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--objects", type=int, default=10000)
    ap.add_argument("--loggers", type=int, default=4)
    ap.add_argument("--format", choices=("csv", "json"), default="csv")
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--all-objects", action="store_true", help="handlog --all-objects")
    ap.add_argument("--json", help="write the result here too")
    args = ap.parse_args()
    handd = os.path.join(args.build, "daemon", "handd")
    handlog = os.path.join(args.build, "clients", "handlog", "handlog")
    work = tempfile.mkdtemp(prefix="handlog-scene-")
    sphere_id, (x, y, z) = sphere_of_the_scenario(handd, handlog)
    scene = os.path.join(work, "scene.toml")
    with open(scene, "w") as f:
        f.write('[[object]]\nid = %d\nshape = "sphere"\nradius = 0.025\nposition = [%r, %r, %r]\n'
                % (sphere_id, x, y, z))
        for i in range(1, args.objects):
            f.write('[[object]]\nid = %d\nshape = "sphere"\nradius = 0.01\n'
                    'position = [%r, %r, 0.0]\n' % (1000 + i, 2.0 + 0.05 * (i % 100),
                                                    2.0 + 0.05 * (i // 100)))
    endpoint = "tcp://127.0.0.1:%d" % free_port()
    daemon = start(handd, endpoint, ["--scene", scene])
    result = {"objects": args.objects, "format": args.format, "all_objects": args.all_objects,
              "duration_s": args.duration, "loggers": []}
    try:
        if not wait_ready(handlog, endpoint):
            print("handd did not start", file=sys.stderr)
            return 1
        logs = []
        for i in range(args.loggers):
            out = os.path.join(work, "out%d" % i)
            cmd = [handlog, "--connect", endpoint, "--" + args.format, "--every-frame",
                   "--duration", str(args.duration)] + (["--all-objects"] if args.all_objects else [])
            with open(out, "wb") as f:
                logs.append((subprocess.Popen(cmd, stdout=f, stderr=subprocess.PIPE), out))
        for p, out in logs:
            _, status, usage = os.wait4(p.pid, 0)
            err = p.stderr.read().decode(errors="replace")
            dropped = sum(int(c) for c in re.findall(r'"framesDropped":\{"count":"(\d+)"', err))
            with open(out, "rb") as f:
                rows = sum(1 for _ in f) - (1 if args.format == "csv" else 0)
            cpu = usage.ru_utime + usage.ru_stime
            result["loggers"].append({
                "rows": rows, "rows_per_s": rows / args.duration, "frames_dropped": dropped,
                "cpu_s": cpu, "cpu_us_per_row": 1e6 * cpu / rows if rows else None,
                "bytes_per_row": os.path.getsize(out) / rows if rows else None,
                "exit_status": os.waitstatus_to_exitcode(status)})
            os.remove(out)
        result["load_average_1min"] = os.getloadavg()[0]
        print(json.dumps(result, indent=2))
        if args.json:
            with open(args.json, "w") as f:
                json.dump(result, f, indent=2)
        return 0 if all(l["exit_status"] == 0 for l in result["loggers"]) else 1
    finally:
        daemon.terminate()
        daemon.wait()
        os.remove(scene)
        os.rmdir(work)


if __name__ == "__main__":
    sys.exit(main())
