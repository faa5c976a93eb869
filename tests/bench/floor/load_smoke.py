#!/usr/bin/env python3
"""handd_load against a server (handd, or handd_floor): both tools give a stream it can read."""
import argparse
import json
import os
import subprocess
import sys
import tempfile

RATE = 200  # Hz: cheap on a loaded CI machine, still 200 frames per client in the window
LATEST_HZ = 50


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--load", required=True)
    ap.add_argument("--daemon", required=True)
    ap.add_argument("--frame-bytes", type=int, default=0,
                    help="the frame size the server was told to send (handd_floor), 0: any")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "load.json")
        cmd = [args.load, "--daemon", args.daemon, "--rate", str(RATE), "--warmup", "0.3",
               "--duration", "1", "--repeat", "1", "--clients", "3", "--fork-clients", "3",
               "--transports", "tcp,unix", "--placement", "free", "--delivery", "latest",
               "--max-rate", str(LATEST_HZ), "--loggers", "2", "--json", out]
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        sys.stdout.write(run.stdout)
        sys.stderr.write(run.stderr)
        if run.returncode != 0:
            return fail(f"handd_load exited {run.returncode}")
        with open(out) as f:
            runs = json.load(f)["runs"]
    kinds = sorted((r["transport"], r["mode"]) for r in runs)
    if kinds != [("tcp", "epoll"), ("tcp", "fork"), ("unix", "epoll")]:
        return fail(f"runs {kinds}")
    for r in runs:
        name = f'{r["transport"]} {r["mode"]}'
        renderers, loggers = r, r["loggers"]
        if r["error"] or r["failed_clients"] or loggers["failed_clients"]:
            return fail(f"{name}: {r['error']!r}, failed {r['failed_clients']}/{loggers['failed_clients']}")
        # LATEST at 50 Hz: about 50 frames a second each, never much more (the rate is a cap).
        fps = renderers["frames_per_client_per_s"]
        if not (0.6 * LATEST_HZ <= fps["min"] and fps["mean"] <= 1.1 * LATEST_HZ):
            return fail(f"{name}: renderers got {fps} frames/s, not about {LATEST_HZ}")
        # The EVERY_FRAME loggers: every tick, none skipped.
        lfps = loggers["frames_per_client_per_s"]
        if lfps["min"] < 0.8 * RATE or lfps["mean"] > 1.05 * RATE:
            return fail(f"{name}: loggers got {lfps} frames/s, not about {RATE}")
        if loggers["seq_gaps"] or loggers["frames_dropped"]:
            return fail(f"{name}: loggers lost {loggers['seq_gaps']} / {loggers['frames_dropped']}")
        # Ages from the server's tick clock: positive, and far below a second on loopback.
        for who, lat in (("renderers", renderers["latency_us"]), ("loggers", loggers["latency_us"])):
            if not (0 < lat["p50"] < 1e6):
                return fail(f"{name}: {who} age p50 {lat['p50']} us")
        if args.frame_bytes and abs(r["bytes_per_frame"] - args.frame_bytes) > 16:
            return fail(f"{name}: {r['bytes_per_frame']} bytes a frame, not {args.frame_bytes}")
    print(f"load_smoke: {len(runs)} runs, every client streamed")
    return 0


def fail(why):
    print(f"load_smoke: FAIL: {why}", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
