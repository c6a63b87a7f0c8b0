#!/usr/bin/env python3
"""Benchmark of "save the last 20 s" at two CPU priorities, in one run (not a test).

  tests/bench/bench_save_last.py [--bin build/bin/set-inspector] [--nice 5,10] [--wait 20]

For each niceness: `serve --save-nice N` on a free port, one MJPEG viewer, `--wait` s of sim time,
POST /api/save_last, then /api/state every 2 s until the clip is done. Prints the render time, the
live stream's fps and the sim's real-time factor while it renders (medians; least RTF), and the ratio
of render times against the first niceness. Load the machine beside it to see the priorities matter.
"""
import argparse, json, os, socket, statistics, subprocess, sys, time, urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def probe(binary, nice, wait):
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    state = lambda: json.load(urllib.request.urlopen(base + "/api/state", timeout=10))
    server = subprocess.Popen([binary, "serve", "--port", str(port), "--save-nice", str(nice)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    viewer = None
    try:
        deadline = time.time() + 60
        while True:
            if server.poll() is not None:
                sys.exit(f"bench_save_last: serve exited: {server.stderr.read().strip()}")
            try:
                state()
                break
            except Exception:
                if time.time() > deadline:
                    sys.exit("bench_save_last: serve did not answer /api/state within 60 s")
                time.sleep(0.3)
        viewer = subprocess.Popen(["curl", "-s", "-N", "-o", "/dev/null", base + "/video.mjpg"])
        while state()["time"] < wait:
            time.sleep(0.5)
        post = urllib.request.Request(base + "/api/save_last", data=b"{}", headers={"Content-Type": "application/json"})
        urllib.request.urlopen(post, timeout=30).read()
        fps, rtf = [], []
        while True:
            time.sleep(2)
            d = state()
            s = d["save_last"]
            if not s["busy"]:
                break
            fps.append(d["video"]["fps"])
            rtf.append(d["real_time_factor"])
        last = s.get("last") or {}
        if s.get("error") or not last:
            sys.exit(f"bench_save_last: the clip failed: {s.get('error')}")
        return {"nice": nice, "frames": last["frames"], "render_s": last["render_seconds"],
                "fps": statistics.median(fps) if fps else float("nan"),
                "rtf": statistics.median(rtf) if rtf else float("nan"), "rtf_min": min(rtf) if rtf else float("nan")}
    finally:
        if viewer:
            viewer.kill()
        server.terminate()
        server.wait()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "bin", "set-inspector"))
    ap.add_argument("--nice", default="5,10", help="comma-separated nicenesses, the first is the baseline")
    ap.add_argument("--wait", type=float, default=20, help="s of sim time before saving (the clip's length, at most 20)")
    a = ap.parse_args()
    rows = [probe(a.bin, int(n), a.wait) for n in a.nice.split(",")]
    print(f"{'nice':>4} {'frames':>6} {'render s':>8} {'ratio':>6} {'stream fps':>10} {'RTF':>5} {'least RTF':>9}")
    for r in rows:
        print(f"{r['nice']:>4} {r['frames']:>6} {r['render_s']:>8.1f} {r['render_s'] / rows[0]['render_s']:>6.2f} "
              f"{r['fps']:>10.1f} {r['rtf']:>5.2f} {r['rtf_min']:>9.2f}")


if __name__ == "__main__":
    main()
