"""Runs one benchmarked process and measures it from outside: wall-clock seconds and its peak
resident set size (GNU /usr/bin/time -f %M, i.e. the exec'd program's own ru_maxrss; measuring
with os.wait4 on a child forked from this Python process would count the forked parent's pages),
plus the compute-only stage timings the process writes with --stats."""

import json
import os
import signal
import subprocess
import tempfile
import threading
import time

GNU_TIME = "/usr/bin/time"


def run(cmd, stats=None, timeout=900, log=None):
    """Returns {"cmd", "rc", "wall_s", "peak_mb", "stderr", "stats", "status", "timed_out"}."""
    if stats and os.path.exists(stats):
        os.remove(stats)
    tfile = None
    full = list(cmd)
    if os.path.exists(GNU_TIME):
        fd, tfile = tempfile.mkstemp(prefix="bench_time_")
        os.close(fd)
        full = [GNU_TIME, "-f", "%M", "-o", tfile] + full
    if not os.path.exists(cmd[0]):
        return {"cmd": cmd, "rc": None, "wall_s": None, "peak_mb": None, "stderr": "",
                "stats": None, "status": "not implemented (no binary)", "timed_out": False}
    t0 = time.perf_counter()
    try:
        p = subprocess.Popen(full, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             start_new_session=True)
    except OSError as e:
        return {"cmd": cmd, "rc": None, "wall_s": None, "peak_mb": None, "stderr": str(e),
                "stats": None, "status": "not implemented (no binary)", "timed_out": False}
    killed = {"v": False}

    def kill():
        killed["v"] = True
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass

    timer = threading.Timer(timeout, kill)
    timer.start()
    out_chunks, err_chunks = [], []
    t_out = threading.Thread(target=lambda: out_chunks.append(p.stdout.read()))
    t_err = threading.Thread(target=lambda: err_chunks.append(p.stderr.read()))
    t_out.start(), t_err.start()
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    timer.cancel()
    t_out.join(), t_err.join()
    p.returncode = os.waitstatus_to_exitcode(status)
    peak = ru.ru_maxrss / 1024.0
    if tfile:
        try:
            peak = int(open(tfile).read().split()[-1]) / 1024.0
        except (ValueError, IndexError):
            pass
        os.remove(tfile)
    err = (err_chunks[0] if err_chunks else b"").decode("utf-8", "replace")
    out = (out_chunks[0] if out_chunks else b"").decode("utf-8", "replace")
    if log:
        with open(log, "a") as f:
            f.write("$ " + " ".join(map(str, cmd)) + f"\n[rc={p.returncode} wall={wall:.2f}s]\n"
                    + out[-4000:] + err[-4000:] + "\n")
    st = None
    if stats and os.path.exists(stats):
        try:
            st = json.load(open(stats))
        except ValueError:
            st = None
    res = {"cmd": [str(c) for c in cmd], "rc": p.returncode, "wall_s": wall,
           "peak_mb": peak, "stderr": err.strip()[-300:], "stdout": out[-20000:],
           "stats": st, "timed_out": killed["v"]}
    if killed["v"]:
        res["status"] = f"failed (timeout {timeout}s)"
    elif p.returncode != 0:
        last = [l for l in err.strip().splitlines() if l.strip()]
        res["status"] = "failed: " + (last[-1][:160] if last else f"exit code {p.returncode}")
    else:
        res["status"] = "ok"
    return res


def expect_outputs(res, *paths):
    """A process that exits 0 without writing its outputs has not implemented the command."""
    if res["status"] == "ok" and not all(os.path.exists(p) for p in paths):
        res["status"] = "not implemented (exit 0, no output)"
    return res
