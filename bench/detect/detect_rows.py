#!/usr/bin/env python3
"""Per-case detection rows of one or two benchmark runs (bench/fidelity/run.py --only detect):
matched/true, false holes, precision, boundary P/R, border recall, and where two summaries are
given, before -> after. docs/detect.md, session 5, uses it.

usage: detect_rows.py SUMMARY.json [SUMMARY_AFTER.json]
"""

import json
import sys


def rows(path):
    out = {}
    for r in json.load(open(path))["detect"]:
        if r["method"] != "scanmend":
            continue
        m = r.get("metrics", {})
        out[r["case"]] = m
    return out


def fmt(m):
    def f(k):
        v = m.get(k)
        return "–" if v is None else (f"{v:.3f}" if isinstance(v, float) else str(v))
    return (f"{m.get('matched')}/{m.get('true_holes')} FP {m.get('false_positives')} "
            f"P {f('precision')} bP/bR {f('boundary_precision')}/{f('boundary_recall')} "
            f"borderR {f('border_recall')}")


def main():
    a = rows(sys.argv[1])
    b = rows(sys.argv[2]) if len(sys.argv) > 2 else None
    for case, m in a.items():
        line = f"{case:28s} {fmt(m)}"
        if b is not None:
            line += "  ->  " + fmt(b.get(case, {}))
        print(line)


if __name__ == "__main__":
    main()
