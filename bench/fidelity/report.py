"""Writes bench/results/report.md and summary.json from one benchmark run."""

import json
import os

import numpy as np

GROUPS = [("geometry", "punched holes, clean"), ("noise", "punched holes, noise 0.3 s"),
          ("colour", "appearance (colour scans, photo-textured model)"),
          ("speed", "dragon, 6 punched holes"),
          ("donor", "donor scans: holes in one scan; a second scan or the other half as donor")]
DET_GROUPS = [("geometry", "punched closed models, clean"),
              ("noise", "punched closed models, noise 0.3 s"),
              ("closed", "intact closed models (0 holes)"), ("real", "bunny_scan real holes"),
              ("open", "open scans (border + real holes)")]
FILL_METHODS = ["scanmend", "scanmend_smooth", "scanmend_detected", "scanmend_donor", "poisson", "cgal_fair", "rim_nearest_colour", "rim_mean_colour"]
FILL_COLS = [("dist_mean", "dist/s mean"), ("dist_p95", "dist/s p95"),
             ("coverage_miss", "uncovered"), ("density", "density"),
             ("density_areal", "areal density"), ("detail", "detail"),
             ("color_de", "ΔE"), ("color_de_truth", "ΔE truth-side"),
             ("seam_pos", "seam pos/s"), ("seam_pos_ref", "(input)"),
             ("seam_pos_truth", "(truth)"), ("seam2_pos", "seam2 pos/s"),
             ("seam2_input", "(input)"), ("seam2_truth", "(truth)"),
             ("seam_col", "seam ΔE"), ("seam_col_ref", "(input)")]


def f(v, d=3):
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "–"
    if isinstance(v, (int, np.integer)):
        return str(v)
    return f"{v:.{d}g}" if abs(v) < 1000 else f"{v:.0f}"


def pct(v):
    return "–" if v is None else f"{100 * v:.1f} %"


def status(run):
    return "ok" if run["status"] == "ok" else f"**{run['status']}**"


def stages_str(st):
    if not st or "stages" not in st:
        return "–"
    agg = {}
    for s in st["stages"]:
        key = "fill_hole_*" if s["name"].startswith("fill_hole_") else s["name"]
        agg[key] = agg.get(key, 0.0) + s["seconds"]
    return "; ".join(f"{k} {v:.2f}" for k, v in agg.items())


def peer_info(results):
    info = {}
    for row in results["fill"] + results["detect"]:
        st = row["run"].get("stats") or {}
        if not row["method"].startswith("scanmend") and row["method"] not in info and st:
            info[row["method"]] = {"version": st.get("version"), "params": st.get("params")}
    return info


def all_row(row):
    return next((h for h in row.get("holes", []) if h["hole"] == "all"), None)


def fill_summary(doc):
    out = []
    for g, title in GROUPS:
        rows = [r for r in doc["fill"] if r["kind"] == g]
        if not rows:
            continue
        out.append(f"\n**{title}** ({len({r['case'] for r in rows})} cases; mean over cases)\n")
        out.append("| method | ok | " + " | ".join(c[1] for c in FILL_COLS) +
                   " | wall s | peak MB |")
        out.append("|---" * (len(FILL_COLS) + 4) + "|")
        for m, mr, ok, cells in method_means(rows, FILL_COLS):
            mems = [r["run"]["peak_mb"] for r in ok if r["run"].get("peak_mb")]
            fails = sorted({r["run"]["status"] for r in mr if r["run"]["status"] != "ok"})
            okcell = f"{len(ok)}/{len(mr)}" + (f" ({'; '.join(fails)})" if fails else "")
            out.append(f"| {m} | {okcell} | " + " | ".join(cells) +
                       f" | {mean_wall(ok)} | {f(np.mean(mems)) if mems else '–'} |")
    return out


def method_means(rows, cols):
    """Per fill method present in `rows`: (method, its rows, its successful rows, the mean of
    each column over the successful rows, formatted)."""
    for m in FILL_METHODS:
        mr = [r for r in rows if r["method"] == m]
        if not mr:
            continue
        ok = [r for r in mr if r["run"]["status"] == "ok" and all_row(r)]
        cells = []
        for key, _ in cols:
            vals = [all_row(r).get(key) for r in ok]
            vals = [v for v in vals if v is not None and np.isfinite(v)]
            v = float(np.mean(vals)) if vals else None
            cells.append(pct(v) if key == "coverage_miss" else f(v))
        yield m, mr, ok, cells


def mean_wall(rows):
    walls = [r["run"]["wall_s"] for r in rows if r["run"].get("wall_s")]
    return f(np.mean(walls)) if walls else "–"


def det_summary(doc):
    out = ["| cases | method | ok | hole recall | hole precision | boundary precision | "
           "boundary recall | false positives | border recall | wall s |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for g, title in DET_GROUPS:
        for m in ("scanmend", "open3d_boundary"):
            rows = [r for r in doc["detect"] if r["kind"] == g and r["method"] == m]
            if not rows:
                continue
            ok = [r for r in rows if "metrics" in r]

            def mean(key):
                v = [r["metrics"].get(key) for r in ok]
                v = [x for x in v if x is not None]
                return f(float(np.mean(v))) if v else "–"
            fp = sum(r["metrics"]["false_positives"] for r in ok) if ok else None
            walls = [r["run"]["wall_s"] for r in ok if r["run"].get("wall_s")]
            fails = sorted({r["run"]["status"] for r in rows if r["run"]["status"] != "ok"})
            out.append(f"| {title} | {m} | {len(ok)}/{len(rows)}"
                       + (f" ({'; '.join(fails)})" if fails else "") +
                       f" | {mean('recall')} | {mean('precision')} | "
                       f"{mean('boundary_precision')} | {mean('boundary_recall')} | "
                       f"{f(fp)} | {mean('border_recall')} | "
                       f"{f(np.mean(walls)) if walls else '–'} |")
    return out


def per_case(doc):
    out = []
    cases = doc["cases"]
    for name, c in cases.items():
        out.append(f"\n### {name}\n")
        out.append(f"{c['kind']}; {c['points']} input points, s = {c['spacing']:.4g}, "
                   f"diagonal {c['diag']:.4g}, colour: {'yes' if c['has_color'] else 'no'}"
                   + (f", noise σ = {c['noise_sigma_over_s']} s" if c["noise_sigma_over_s"] else "")
                   + f"; {len(c['holes'])} scored true holes"
                   + (f" ({c['minor_holes']} minor holes below 1.5 s not scored)"
                      if c["minor_holes"] else "") + ".\n")
        if c["holes"] and c["kind"] in ("geometry", "noise", "colour", "speed"):
            out.append("| hole | r/diag | r/s | removed points | rim points |")
            out.append("|---|---|---|---|---|")
            for h in c["holes"]:
                out.append(f"| {h['id']} | {h['radius_over_diag']:.3f} | {h['radius_over_s']:.1f} |"
                           f" {f(h['removed'])} | {h['rim']} |")
            out.append("")
        det = [r for r in doc["detect"] if r["case"] == name]
        if det:
            out.append("Detection:\n")
            out.append("| method | status | true | detected | matched | FP | recall | precision |"
                       " boundary P | boundary R | border R | wall s | peak MB | compute s |")
            out.append("|---" * 14 + "|")
            for r in det:
                m = r.get("metrics", {})
                st = r["run"].get("stats") or {}
                out.append(f"| {r['method']} | {status(r['run'])} | {f(m.get('true_holes'))} | "
                           f"{f(m.get('detected'))} | {f(m.get('matched'))} | "
                           f"{f(m.get('false_positives'))} | {f(m.get('recall'))} | "
                           f"{f(m.get('precision'))} | {f(m.get('boundary_precision'))} | "
                           f"{f(m.get('boundary_recall'))} | {f(m.get('border_recall'))} | "
                           f"{f(r['run'].get('wall_s'))} | {f(r['run'].get('peak_mb'))} | "
                           f"{stages_str(st)} |")
            out.append("")
        fill = [r for r in doc["fill"] if r["case"] == name]
        if fill:
            out.append("Fill, per hole (`all` = all holes pooled):\n")
            out.append("| method | hole | new pts | removed | " +
                       " | ".join(c[1] for c in FILL_COLS) + " |")
            out.append("|---" * (len(FILL_COLS) + 4) + "|")
            for r in fill:
                if r["run"]["status"] != "ok" or "holes" not in r:
                    out.append(f"| {r['method']} | all | {status(r['run'])} |" +
                               " |" * (len(FILL_COLS) + 1))
                    continue
                for h in r["holes"]:
                    cells = [pct(h.get(k)) if k == "coverage_miss" else f(h.get(k))
                             for k, _ in FILL_COLS]
                    out.append(f"| {r['method']} | {h['hole']} | {h['new_points']} | "
                               f"{h['removed_points']} | " + " | ".join(cells) + " |")
            out.append("\nTimings (whole process: wall clock and peak RSS; compute-only: the "
                       "process's own stage timer):\n")
            out.append("| method | status | wall s | peak MB | compute-only stages (s) |")
            out.append("|---|---|---|---|---|")
            seen = set()
            for r in fill:
                key = (r["method"] if not r["method"].startswith("rim_") else "colour baselines")
                if key in seen:
                    continue
                seen.add(key)
                out.append(f"| {key} | {status(r['run'])} | {f(r['run'].get('wall_s'))} | "
                           f"{f(r['run'].get('peak_mb'))} | {stages_str(r['run'].get('stats'))} |")
        pics = doc["pictures"].get(name)
        if pics:
            out += pictures_md(pics)
    return out


def pic(p, alt):
    if p and p.get("file"):
        return f"![{alt}]({p['file']})"
    return f"*{alt}: unavailable ({p['status'] if p else 'not rendered'})*"


def pictures_md(p):
    out = ["\nPictures (scanmend render):\n",
           "| input | detected holes | scanmend result |", "|---|---|---|",
           f"| {pic(p.get('input'), 'input')} | {pic(p.get('detected'), 'detected')} | "
           f"{pic(p.get('result'), 'result') if 'result' in p else '–'} |"]
    if p.get("closeups"):
        out += ["", "| hole | scanmend fill | Poisson peer fill |", "|---|---|---|"]
        for c in p["closeups"]:
            out.append(f"| {c['hole']} | {pic(c['scanmend'], 'scanmend')} | "
                       f"{pic(c['poisson'], 'Poisson')} |")
    return out


def scaling_plot(rows, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    fig, ax = plt.subplots(figsize=(5, 3.6), dpi=80)
    any_line = False
    for cmd in ("info", "normals", "detect", "fill", "fill_small"):
        pts = [(r["points"], r["run"]["wall_s"]) for r in rows
               if r["command"] == cmd and r["run"]["status"] == "ok"]
        if pts:
            any_line = True
            ax.loglog(*zip(*pts), "o-", label=cmd)
    ns = sorted({r["points"] for r in rows})
    if ns:
        ax.loglog(ns, [1e-6 * n for n in ns], ":", color="grey", label="linear (slope 1)")
    ax.set_xlabel("points")
    ax.set_ylabel("seconds (whole process)")
    ax.set_title("scanmend scaling, resampled dragon" + ("" if any_line else
                                                          " (no command implemented)"))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return os.path.basename(path)


def scaling_md(sc):
    out = ["| points | command | status | wall s | peak MB | compute-only stages (s) |",
           "|---|---|---|---|---|---|"]
    for r in sc["rows"]:
        out.append(f"| {r['points']} | {r['command']} | {status(r['run'])} | "
                   f"{f(r['run'].get('wall_s'))} | {f(r['run'].get('peak_mb'))} | "
                   f"{stages_str(r['run'].get('stats'))} |")
    out.append("")
    if sc["exponents"]:
        out.append("Fitted exponent of seconds ∝ points^k (least squares on log-log): " +
                   ", ".join(f"{k} k = {v:.2f}" for k, v in sc["exponents"].items()) + ".")
    else:
        out.append("Fitted exponent: none (fewer than two successful sizes for every command).")
    if sc.get("plot"):
        out.append(f"\n![scaling]({sc['plot']})")
    return out


def write(doc, out_dir):
    m = doc["machine"]
    L = ["# scanmend fidelity and speed benchmark", "",
         f"Generated {doc['generated']} by `scripts/bench` ({doc['mode']}), "
         f"{doc['total_seconds']:.0f} s end to end. Every number below comes from this run. "
         "See docs/benchmark.md for what each case and metric means.", "",
         f"Machine: {m['nproc']} cores ({m['cpu']}), {f(m['mem_gb'])} GB RAM, {m['os']}; "
         f"load average at start {', '.join('%.1f' % x for x in m['loadavg_start'])}, "
         f"at end {', '.join('%.1f' % x for x in m['loadavg_end'])} (the machine is shared: "
         f"a high load inflates every time). Python {m['python']}, numpy {m['numpy']}, "
         f"scipy {m['scipy']}, Open3D {m['open3d']}. scanmend: `{doc['scanmend_binary']}` "
         f"({doc['scanmend_version'] or 'missing'}).", "",
         "Timing: every method runs as its own process; *wall s* is the whole process's wall "
         "clock, *peak MB* its peak resident set size (GNU `/usr/bin/time -f %M`); "
         "*compute-only* stages are the process's own timer written with `--stats` (scanmend and "
         "the peers use the same stats format).", "",
         "## Summary: fill", "",
         "dist/s: distance of new points to the true surface over s; uncovered: removed true "
         "points farther than 1.5 s from any output point; density: median NN spacing of new "
         "points / input's; areal density: points per area (8-NN) of new points more than 2 s "
         "inside the hole / the removed truth's; detail: surface variation of new points / removed true points'; "
         "ΔE: CIE76 of new points against the nearest removed true point; ΔE truth-side: of every "
         "removed true point against the nearest output point (new or input, so an open region "
         "scores the rim colour beside it); seam: step at the rim (new points "
         "near the rim against input neighbours) with the same among input rim points and among "
         "the removed true points near the rim (what a perfect fill scores) in brackets; seam2: the two-sided step (the same new points against all their output neighbours), with input points 2-4 s outside the hole against input neighbours, and the truth, in brackets. Colour baselines use the removed true positions (oracle geometry), so only "
         "their colour columns mean anything."]
    L += fill_summary(doc)
    L += ["", "## Summary: detection", ""] + det_summary(doc)
    if doc.get("scaling"):
        L += ["", "## Scaling (dragon resampled from its mesh, area-weighted, seed 7)", "",
              "`fill`: the six punched holes (radius 3 % of the diagonal) on their true rims; "
              "`fill_small`: the same resampling with three holes of radius 0.6 % instead, the "
              "fill's worst case at scale (a hole's candidate cover grows with the scan's area "
              "over the hole's).", ""]
        L += scaling_md(doc["scaling"])
    L += ["", "## Peers: versions and parameters", ""]
    for k, v in doc["peers"].items():
        L.append(f"- **{k}**: version {v['version']}; parameters `{json.dumps(v['params'])}`")
    L.append("- **cgal_fair**: CGAL 5.5 `triangulate_refine_and_fair_hole`, default parameters, "
             "built in Release with -DNDEBUG (bench/peers/cgal_fill).")
    L += ["", "## Per model and per hole"]
    L += per_case(doc)
    with open(os.path.join(out_dir, "report.md"), "w") as fh:
        fh.write("\n".join(L) + "\n")
    with open(os.path.join(out_dir, "summary.json"), "w") as fh:
        json.dump(doc, fh, indent=1, default=lambda o: o.tolist() if hasattr(o, "tolist")
                  else str(o))


README_BEGIN = "<!-- bench:summary:begin (written by scripts/bench; do not edit) -->"
README_END = "<!-- bench:summary:end -->"
README_COLS = [("dist_mean", "dist/s"), ("coverage_miss", "uncovered"), ("color_de", "ΔE"),
               ("color_de_truth", "ΔE truth-side"),
               ("seam_pos", "seam pos/s"), ("seam_pos_truth", "(truth)"),
               ("seam2_pos", "seam2 pos/s"), ("seam2_input", "(input)")]


def readme_summary(doc, rel):
    """The README's block: the fill summary (scanmend against its peers, mean over cases),
    the detection summary, the scaling exponents and the before/after picture; `rel` is the
    results folder relative to the README."""
    L = [README_BEGIN, "",
         f"Benchmark run {doc['generated']} ({doc['mode']}, {doc['total_seconds']:.0f} s end to "
         f"end, load average at start {doc['machine']['loadavg_start'][0]:.1f}); full tables "
         f"in [{rel}/report.md]({rel}/report.md).", "",
         "| cases | method | ok | " + " | ".join(c[1] for c in README_COLS) + " | wall s |",
         "|---" * (len(README_COLS) + 4) + "|"]
    for g, title in GROUPS:
        rows = [r for r in doc["fill"] if r["kind"] == g]
        for m, mr, ok, cells in method_means(rows, README_COLS):
            L.append(f"| {title} | {m} | {len(ok)}/{len(mr)} | " + " | ".join(cells) +
                     f" | {mean_wall(ok)} |")
    L += ["", "Detection (hole recall / precision, mean over cases):", ""]
    L += ["| cases | scanmend | Open3D boundary points |", "|---|---|---|"]
    for g, title in DET_GROUPS:
        cell = {}
        for m in ("scanmend", "open3d_boundary"):
            ok = [r for r in doc["detect"] if r["kind"] == g and r["method"] == m
                  and "metrics" in r]
            if not ok:
                cell[m] = "–"
                continue
            rec = [r["metrics"].get("recall") for r in ok if r["metrics"].get("recall") is not None]
            pre = [r["metrics"].get("precision") for r in ok
                   if r["metrics"].get("precision") is not None]
            fp = sum(r["metrics"]["false_positives"] for r in ok)
            cell[m] = (f"{f(float(np.mean(rec))) if rec else '–'} / "
                       f"{f(float(np.mean(pre))) if pre else '–'} ({fp} false)")
        if any(v != "–" for v in cell.values()):
            L.append(f"| {title} | {cell['scanmend']} | {cell['open3d_boundary']} |")
    sc = doc.get("scaling")
    if sc and sc.get("exponents"):
        L += ["", "Scaling on the resampled dragon (" +
              ", ".join(str(n) for n in sorted({r["points"] for r in sc["rows"]})) +
              " points), fitted exponent of time ∝ points^k: " +
              ", ".join(f"{k} {v:.2f}" for k, v in sc["exponents"].items()) + "."]
    ba = next((p["before_after"] for p in doc["pictures"].values() if p.get("before_after")), None)
    if ba and ba.get("file"):
        L += ["", f"![before and after]({rel}/{ba['file']})", "",
              f"*{ba['case']}, hole {ba['hole']}: the input, scanmend's fill, the Screened "
              "Poisson peer's fill (scanmend render).*"]
    L += ["", README_END]
    return L


def update_readme(doc, readme, out_dir):
    """Replaces the block between the README's markers (appends one if it has none)."""
    text = open(readme).read()
    rel = os.path.relpath(os.path.abspath(out_dir), os.path.dirname(os.path.abspath(readme)))
    block = "\n".join(readme_summary(doc, rel))
    if README_BEGIN in text and README_END in text:
        head, rest = text.split(README_BEGIN, 1)
        tail = rest.split(README_END, 1)[1]
        text = head + block + tail
    else:
        text = text.rstrip("\n") + "\n\n## Benchmark summary\n\n" + block + "\n"
    tmp = readme + ".tmp"
    with open(tmp, "w") as fh:
        fh.write(text)
    os.replace(tmp, readme)
