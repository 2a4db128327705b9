#!/usr/bin/env python3
"""turntable-throughput.py OLD NEW [RUNS] - a turntable's throughput with
writes against without, for two shearwarp programs taking turns.

Each run renders --turntable 36 at 512x512 into a fresh folder with
--stats. ratio: the frames' render times (--stats render_ms) over the wall
time after preparation (frames_wall_ms where the program reports it; else
the process's wall time less classification and encoding, which also
counts reading the volume). ext: that second measure for every program.
cpu: the process's user and system time, its children's (ffmpeg)
included. Medians of RUNS (default 5) runs; OLD runs PNG only (it has no
other formats). docs/benchmarks.md has a table made with it."""
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

BRAIN = ["/usr/share/doc/libvolpack1-dev/examples/brainsmall.den",
         "--dims", "128x128x84", "--header-bytes", "62"]
VOLUMES = {"demo": ["--demo"], "brainsmall": BRAIN,
           "colin27": ["/usr/share/mricron/templates/ch2better.nii.gz"]}
OUTPUTS = [("png default", "f-%03d.png", []),
           ("png fast", "f-%03d.png", ["--png-compression", "fast"]),
           ("jpeg", "f-%03d.jpg", []),
           ("mp4", "head.mp4", [])]


def run(exe, volume, name, extra, scratch):
    out = os.path.join(scratch, "out")
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    stats = os.path.join(scratch, "stats.json")
    cmd = [exe] + VOLUMES[volume] + ["--quiet", "--turntable", "36", "--size", "512x512",
                                      "-o", os.path.join(out, name), "--stats", stats] + extra
    t0 = time.monotonic()
    child = subprocess.Popen(cmd)
    _, status, usage = os.wait4(child.pid, 0)
    wall = (time.monotonic() - t0) * 1e3
    if status != 0:
        sys.exit("failed: " + " ".join(cmd))
    with open(stats) as f:
        s = json.load(f)
    render = sum(s["render_ms"])
    ext = wall - s["classify_ms"] - s["encode_ms"]
    size = sum(os.path.getsize(os.path.join(out, n)) for n in os.listdir(out))
    return {"render": render, "after": s.get("frames_wall_ms", ext), "ext": ext,
            "cpu": (usage.ru_utime + usage.ru_stime) * 1e3, "bytes": size}


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    programs = [("old", sys.argv[1]), ("new", sys.argv[2])]
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    scratch = tempfile.mkdtemp(prefix="sw-throughput.")
    try:
        for volume in VOLUMES:
            for label, name, extra in OUTPUTS:
                got = {"old": [], "new": []}
                for _ in range(runs):
                    for tag, exe in programs:
                        if tag == "old" and label != "png default":
                            continue
                        got[tag].append(run(exe, volume, name, extra, scratch))
                for tag, rs in got.items():
                    if not rs:
                        continue
                    med = lambda k: statistics.median(r[k] for r in rs)
                    ratio = statistics.median(r["render"] / r["after"] for r in rs)
                    ext = statistics.median(r["render"] / r["ext"] for r in rs)
                    print(f"{volume:10s} {label:12s} {tag}: ratio {ratio:.2f} ext {ext:.2f} "
                          f"render {med('render'):7.1f} ms after-prep {med('after'):7.1f} ms "
                          f"cpu {med('cpu'):7.1f} ms bytes {med('bytes'):.0f}", flush=True)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
