#!/usr/bin/env python3
"""Does `handlog --json --every-frame` keep up with a 1 kHz daemon? Runs handd (sim:demo, as
a new user would), a second client beside it, and handlog for DURATION seconds; reports the
frames handlog printed, the gaps in their sequence numbers, the frames the daemon said it
dropped, and handlog's own CPU time per frame (from wait4, so the reader here is not counted).

    tests/bench/handlog_keepup.py --build build/release --duration 60 [--json OUT]
"""

import argparse
import json
import os
import re
import socket
import subprocess
import sys
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_ready(handlog, endpoint, deadline):
    while time.monotonic() < deadline:
        r = subprocess.run([handlog, "--connect", endpoint, "--count", "1"],
                           capture_output=True, timeout=10)
        if r.returncode == 0:
            return True
        time.sleep(0.1)
    return False


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--scenario", default="demo")
    ap.add_argument("--json", help="write the result here too")
    args = ap.parse_args()
    handd = os.path.join(args.build, "daemon", "handd")
    handlog = os.path.join(args.build, "clients", "handlog", "handlog")
    endpoint = "tcp://127.0.0.1:%d" % free_port()

    daemon = subprocess.Popen([handd, "--listen", endpoint, "--rate", "1000", "--glove",
                               "sim:" + args.scenario, "--tracker", "sim:" + args.scenario],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    other = None
    try:
        if not wait_ready(handlog, endpoint, time.monotonic() + 15):
            print("handd did not start", file=sys.stderr)
            return 1
        # The other client: a renderer-like LATEST subscription at 90 frames/s.
        other = subprocess.Popen([handlog, "--connect", endpoint, "--json", "--rate", "90"],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        log = subprocess.Popen([handlog, "--connect", endpoint, "--json", "--every-frame",
                                "--duration", str(args.duration)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        seq_re = re.compile(rb'^\{"seq":"(\d+)"')
        frames = gaps = missing = 0
        last = None
        json_bytes = 0
        for line in log.stdout:
            m = seq_re.match(line)
            if not m:
                continue
            seq = int(m.group(1))
            if last is not None and seq != last + 1:
                gaps += 1
                missing += seq - last - 1
            last = seq
            frames += 1
            json_bytes += len(line)
        _, status, usage = os.wait4(log.pid, 0)
        stderr = log.stderr.read().decode(errors="replace")
        dropped = sum(int(c) for c in re.findall(r'"framesDropped":\{"count":"(\d+)"', stderr))
        cpu = usage.ru_utime + usage.ru_stime
        result = {
            "duration_s": args.duration,
            "scenario": args.scenario,
            "frames": frames,
            "frames_per_s": frames / args.duration,
            "gaps": gaps,
            "missing_seq": missing,
            "frames_dropped_events": dropped,
            "handlog_user_s": usage.ru_utime,
            "handlog_sys_s": usage.ru_stime,
            "handlog_cpu_us_per_frame": 1e6 * cpu / frames if frames else None,
            "handlog_core_fraction": cpu / args.duration,
            "json_bytes_per_frame": json_bytes / frames if frames else None,
            "exit_status": os.waitstatus_to_exitcode(status),
            "load_average_1min": os.getloadavg()[0],
        }
        print(json.dumps(result, indent=2))
        if args.json:
            with open(args.json, "w") as f:
                json.dump(result, f, indent=2)
        return 0 if result["exit_status"] == 0 else 1
    finally:
        for p in (other, daemon):
            if p is not None:
                p.terminate()
                try:
                    p.wait(10)
                except subprocess.TimeoutExpired:
                    p.kill()


if __name__ == "__main__":
    sys.exit(main())
