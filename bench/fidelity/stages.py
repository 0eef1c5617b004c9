"""Compute-only stage timer writing scanmend's --stats format:
{"stages": [{"name": ..., "seconds": t}], "seconds_total": t, "peak_rss_mb": m}."""

import json
import resource
import time


class Stages:
    def __init__(self):
        self.stages = []
        self._t0 = time.perf_counter()
        self._name, self._t = None, None

    def start(self, name):
        self.stop()
        self._name, self._t = name, time.perf_counter()

    def stop(self):
        if self._name is not None:
            self.stages.append({"name": self._name, "seconds": time.perf_counter() - self._t})
            self._name = None

    def write(self, path, **extra):
        self.stop()
        doc = {"stages": self.stages,
               "seconds_total": sum(s["seconds"] for s in self.stages),
               "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0}
        doc.update(extra)
        if path:
            with open(path, "w") as f:
                json.dump(doc, f, indent=1)
