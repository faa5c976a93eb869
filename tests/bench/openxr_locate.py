#!/usr/bin/env python3
"""The cost of xrLocateHandJointsEXT in XR_APILAYER_handd_hand_tracking: p50/p99 of the call.

Starts handd on sim:hand-over (two hands, 1 kHz), then the tests' OpenXR application
(tests/openxr/app) through the real loader with the layer alone (no validation layer) on the
test runtime, which times RUNS x CALLS calls of xrLocateHandJointsEXT (right hand, LOCAL space,
at the time of the call) and of xrLocateSpace, the runtime's call the layer makes in each.
Prints each run and the medians over runs, with the load average; --json writes them.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--calls", type=int, default=100000)
    ap.add_argument("--json", help="write the result here too")
    args = ap.parse_args()
    handd = os.path.join(args.build, "daemon", "handd")
    app = os.path.join(args.build, "tests", "openxr", "handd_test_xr_app")
    if not os.path.exists(app):
        print("no %s (built with the tests, libopenxr-dev)" % app, file=sys.stderr)
        return 0
    with tempfile.TemporaryDirectory(prefix="handd_xr_bench_") as tmp:
        socket = os.path.join(tmp, "handd.sock")
        config = os.path.join(tmp, "openxr-layer.toml")
        with open(config, "w") as f:
            f.write('endpoint = "unix:%s"\n' % socket)
        daemon = subprocess.Popen([handd, "--listen", "unix:" + socket, "--glove",
                                   "sim:hand-over", "--tracker", "sim:hand-over"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        env = dict(os.environ)
        env.update({
            "XR_RUNTIME_JSON": os.path.join(args.build, "tests", "openxr", "test_runtime.json"),
            "XR_API_LAYER_PATH": os.path.join(args.build, "openxr", "explicit.d"),
            "XR_ENABLE_API_LAYERS": "XR_APILAYER_handd_hand_tracking",
            "HANDD_OPENXR_CONFIG": config,
            "HANDD_OPENXR_LAYER_DISABLE": "1",
        })
        try:
            deadline = time.monotonic() + 15
            while not os.path.exists(socket) and time.monotonic() < deadline:
                time.sleep(0.05)
            proc = subprocess.Popen([app, "hands"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                    env=env, text=True)
            if proc.stdout.readline().strip() != "ready":
                print("the OpenXR app did not start", file=sys.stderr)
                return 1
            # Until the layer's reader has handd's frames: the right hand active.
            while True:
                proc.stdin.write("bench 1\n")
                proc.stdin.flush()
                if proc.stdout.readline().split()[-1] == "1" or time.monotonic() > deadline:
                    break
                time.sleep(0.05)
            runs = []
            for _ in range(args.runs):
                proc.stdin.write("bench %d\n" % args.calls)
                proc.stdin.flush()
                v = [int(x) for x in proc.stdout.readline().split()]
                runs.append({"joints_p50_ns": v[0], "joints_p99_ns": v[1], "joints_max_ns": v[2],
                             "space_p50_ns": v[3], "space_p99_ns": v[4], "space_max_ns": v[5],
                             "active": v[6], "calls": args.calls})
                print("xrLocateHandJointsEXT p50 %d ns p99 %d ns max %d ns; xrLocateSpace "
                      "p50 %d ns p99 %d ns; active %d of %d" % (v[0], v[1], v[2], v[3], v[4],
                                                                v[6], args.calls))
            proc.stdin.write("quit\n")
            proc.stdin.flush()
            proc.wait(timeout=10)
        finally:
            daemon.terminate()
            daemon.wait(timeout=10)
    result = {key: statistics.median(r[key] for r in runs) for key in runs[0]}
    result["runs"] = runs
    result["loadavg"] = os.getloadavg()
    print("median of %d runs: xrLocateHandJointsEXT p50 %.0f ns, p99 %.0f ns; xrLocateSpace "
          "p50 %.0f ns; load average %.2f %.2f %.2f" % (
              args.runs, result["joints_p50_ns"], result["joints_p99_ns"],
              result["space_p50_ns"], *result["loadavg"]))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
