#!/usr/bin/env python3
"""Can one authorised client cost handd's loop its ticks? Runs handd (sim:demo at 1 kHz, as a
new user would), an EVERY_FRAME logger (handlog --every-frame), and a client on the daemon's
Unix socket (authorised as the daemon's own user) that loads scenes of OBJECTS objects back
to back, IN_FLIGHT requests outstanding, for DURATION seconds. Reports the loop's lowest
per-second tick rate and the ticks it missed (from handd's --status lines), the logger's
gaps and the frames the daemon told it it dropped, and how many loads were accepted and
refused (a refusal names the limit). With --io-threads N the daemon serves its sessions on N
shards; --viewers K adds K LATEST viewers at 30 frames a second (handlog --rate 30, output
discarded), spread with the logger over the shards.

    PYTHONPATH=build/release/clients/python tests/bench/scene_storm.py \
        --build build/release [--handd PATH] [--duration 8] [--objects 1024] [--in-flight 4] \
        [--io-threads N] [--viewers K]
"""

import argparse
import json
import os
import re
import select
import socket
import subprocess
import sys
import tempfile
import threading
import time

from handd_client import handd_pb2 as pb
from handd_client.framing import DelimitedReader, encode_delimited

STATUS_RE = re.compile(rb"tick ([0-9.]+) Hz p99 (\d+)us max (\d+)us missed (\d+)")


def scene_control(objects, request_id):
    c = pb.ClientMessage()
    c.control.request_id = request_id
    for i in range(objects):
        o = c.control.load_scene.objects.add()
        o.id = i + 1
        o.shape.kind = pb.SHAPE_KIND_SPHERE
        o.shape.radius = 0.02
        # A grid far from the hand: the loads cost what parsing and swapping cost, not contacts.
        o.world_from_object.position.x = 1.0 + 0.05 * (i % 32)
        o.world_from_object.position.y = 1.0 + 0.05 * (i // 32)
        o.world_from_object.position.z = 0.5
        o.world_from_object.orientation.w = 1.0
        o.mu_max = 0.5
    return c


def count_frames(stream, counts):
    seq_re = re.compile(rb'^\{"seq":"(\d+)"')
    last = None
    for line in stream:
        m = seq_re.match(line)
        if not m:
            continue
        seq = int(m.group(1))
        if last is not None and seq != last + 1:
            counts[1] += 1
            counts[2] += seq - last - 1
        last = seq
        counts[0] += 1


def thread_cpu(pid):
    """CPU seconds (utime + stime) of each named thread of `pid`: the loop's own cost, which
    the host's noise does not inflate the way it does missed ticks. Threads of one name add
    up: "handd" is the main thread and the worker that prepares the loads together."""
    out = {}
    tick = os.sysconf("SC_CLK_TCK")
    for tid in os.listdir("/proc/%d/task" % pid):
        try:
            with open("/proc/%d/task/%s/stat" % (pid, tid)) as f:
                text = f.read()
        except OSError:
            continue
        name = text[text.index("(") + 1:text.rindex(")")]
        fields = text[text.rindex(")") + 2:].split()
        out[name] = out.get(name, 0.0) + (int(fields[11]) + int(fields[12])) / tick
    return out


def connect_unix(path, deadline):
    while True:
        s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            s.connect(path)
            return s
        except OSError:
            s.close()
            if time.monotonic() > deadline:
                raise
            time.sleep(0.05)


def storm(path, objects, in_flight, duration):
    """Loads scenes for `duration` s with `in_flight` outstanding; returns (ok, refused,
    refusal texts seen)."""
    s = connect_unix(path, time.monotonic() + 15)
    hello = pb.ClientMessage()
    hello.hello.protocol_major = 1
    hello.hello.protocol_minor = 4
    hello.hello.client_name = "scene-storm"
    hello.hello.subscription.no_frames = True
    s.sendall(encode_delimited(hello))
    reader = DelimitedReader(64 * 1024 * 1024)
    # Serialised once per request id modulo 1024: building 1024 objects in Python per request
    # would make the client, not the daemon, the bottleneck.
    payloads = [encode_delimited(scene_control(objects, i + 1)) for i in range(in_flight)]
    sent = ok = refused = 0
    texts = set()
    outstanding = 0
    end = time.monotonic() + duration
    welcomed = False
    while time.monotonic() < end or outstanding:
        while welcomed and outstanding < in_flight and time.monotonic() < end:
            s.sendall(payloads[sent % in_flight])
            sent += 1
            outstanding += 1
        r, _, _ = select.select([s], [], [], 1.0)
        if not r:
            if time.monotonic() > end + 5:
                break
            continue
        data = s.recv(1 << 20)
        if not data:
            break
        reader.feed(data)
        while True:
            body = reader.next()
            if body is None:
                break
            m = pb.ServerMessage()
            m.ParseFromString(body)
            if m.HasField("welcome"):
                welcomed = True
            elif m.HasField("control_reply"):
                outstanding -= 1
                if m.control_reply.ok:
                    ok += 1
                else:
                    refused += 1
                    texts.add(m.control_reply.message)
    s.close()
    return ok, refused, sorted(texts)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--handd", help="the daemon (default: BUILD/daemon/handd)")
    ap.add_argument("--duration", type=float, default=8.0)
    ap.add_argument("--objects", type=int, default=1024)
    ap.add_argument("--in-flight", type=int, default=4)
    ap.add_argument("--logger-contents", default="measured,corrected,sensors",
                    help="what the logger subscribes to (objects: 1024 poses a frame, 60 MB/s)")
    ap.add_argument("--io-threads", type=int, default=0,
                    help="[server] io_threads of the daemon (0: its default, half the cores)")
    ap.add_argument("--viewers", type=int, default=0,
                    help="LATEST viewers at 30 frames a second beside the logger")
    ap.add_argument("--json", help="write the result here too")
    args = ap.parse_args()
    handd = args.handd or os.path.join(args.build, "daemon", "handd")
    handlog = os.path.join(args.build, "clients", "handlog", "handlog")
    tmp = tempfile.mkdtemp(prefix="handd-storm-")
    sock = os.path.join(tmp, "handd.sock")
    err_path = os.path.join(tmp, "handd.err")
    config = []
    if args.io_threads:
        config_path = os.path.join(tmp, "handd.toml")
        with open(config_path, "w") as f:
            f.write("[server]\nio_threads = %d\n" % args.io_threads)
        config = ["--config", config_path]
    with open(err_path, "wb") as err:
        daemon = subprocess.Popen([handd] + config + [
                                   "--listen", "unix:" + sock, "--rate", "1000",
                                   "--glove", "sim:demo", "--tracker", "sim:demo", "--status",
                                   "--duration", str(args.duration + 30)],
                                  stdout=subprocess.DEVNULL, stderr=err)
    log = None
    viewers = []
    # handlog prints events (each SceneChanged with its 1024 objects) on stderr: to a file, so
    # that a pipe nobody reads cannot stall it.
    log_err = open(os.path.join(tmp, "handlog.err"), "w+b")
    try:
        connect_unix(sock, time.monotonic() + 15).close()
        log = subprocess.Popen([handlog, "--connect", "unix:" + sock, "--json", "--every-frame",
                                "--contents", args.logger_contents, "--duration", str(args.duration + 2)],
                               stdout=subprocess.PIPE, stderr=log_err)
        counts = [0, 0, 0]  # frames, gaps, frames missing in them
        reader = threading.Thread(target=count_frames, args=(log.stdout, counts))
        reader.start()  # read as it comes: a full pipe would stall handlog, not the daemon
        for _ in range(args.viewers):
            viewers.append(subprocess.Popen(
                [handlog, "--connect", "unix:" + sock, "--json", "--rate", "30",
                 "--duration", str(args.duration + 2)],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        time.sleep(1.0)
        with open(err_path, "rb") as f:
            mark = len(f.read())
        t0 = time.monotonic()
        cpu0 = thread_cpu(daemon.pid)
        ok, refused, texts = storm(sock, args.objects, args.in_flight, args.duration)
        cpu1 = thread_cpu(daemon.pid)
        elapsed = time.monotonic() - t0
        cpu = {name: round(100.0 * (cpu1[name] - cpu0.get(name, 0.0)) / elapsed, 1)
               for name in cpu1 if name == "handd" or name.startswith("handd-")}
        reader.join()
        frames, gaps, missing = counts
        log.wait()
        log_err.seek(0)
        stderr = log_err.read().decode(errors="replace")
        dropped = sum(int(c) for c in re.findall(r'"framesDropped":\{"count":"(\d+)"', stderr))
        with open(err_path, "rb") as f:
            lines = f.read()[mark:].splitlines()
        rates, p99s, missed = [], [], []
        for line in lines:
            m = STATUS_RE.search(line)
            if m:
                rates.append(float(m.group(1)))
                p99s.append(int(m.group(2)))
                missed.append(int(m.group(4)))
        # The window's first and last lines straddle its edges; the ones between are whole
        # seconds of the storm.
        inner = rates[1:-1] if len(rates) > 2 else rates
        result = {
            "loads_ok": ok, "loads_refused": refused, "loads_per_s": round(ok / elapsed, 1),
            "refusal_example": texts[0] if texts else None,
            "thread_cpu_percent": cpu,
            "tick_rate_min_hz": min(inner) if inner else None,
            "jitter_p99_worst_us": max(p99s) if p99s else None,
            "missed_in_window": (missed[-1] - missed[0]) if missed else None,
            "logger_frames": frames, "logger_gaps": gaps, "logger_missing": missing,
            "logger_told_dropped": dropped,
            "logger_exit": log.returncode,
            "logger_stderr_tail": stderr[-200:],
        }
        print(json.dumps(result, indent=2))
        if args.json:
            with open(args.json, "w") as f:
                json.dump(result, f, indent=2)
        return 0
    finally:
        if log and log.poll() is None:
            log.kill()
        for v in viewers:
            if v.poll() is None:
                v.kill()
            v.wait()
        daemon.terminate()
        try:
            daemon.wait(10)
        except subprocess.TimeoutExpired:
            daemon.kill()


if __name__ == "__main__":
    sys.exit(main())
