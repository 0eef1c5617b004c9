#!/usr/bin/python3
"""scanmend fidelity and speed benchmark driver (issue 7). Run through scripts/bench.

usage: run.py [--quick] [--only detect|fill|scaling] [--work DIR] [--scanmend BIN]
              [--cgal BIN] [--out DIR]
"""

import argparse
import datetime
import json
import os
import platform
import shutil
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
import cases  # noqa: E402
import metrics  # noqa: E402
import plyio  # noqa: E402
import report  # noqa: E402
from runner import expect_outputs, run  # noqa: E402

PY = "/usr/bin/python3"
PEERS = os.path.join(REPO, "bench", "peers")
MODELS = ["bunny_closed", "armadillo", "rocker_arm"]
SCALING_HOLES = 6  # ball holes punched in each resampled dragon (radius 3 % of the diagonal)
# A second resampling with small holes (radius 0.6 % of the diagonal): a hole's candidate cover
# grows with the scan's area over the hole's, so small holes are the fill's worst case at scale
# (docs/select.md, "Small holes on large scans").
SCALING_SMALL_HOLES, SCALING_SMALL_RADIUS = 3, 0.006
README_CASE = "bunny_photo_holes"  # the README's before/after picture
SEEDS = {"bunny_closed": 11, "armadillo": 12, "rocker_arm": 13, "room_fragment_rgb": 14,
         "kinect_tabletop_rgb": 15, "bunny_photo": 16, "dragon": 17, "dragon/0": 18,
         "room_fragment_rgb/0": 19}


def log(msg):
    print(f"[bench {time.strftime('%H:%M:%S')}] {msg}", flush=True)


def fill_case_specs(quick):
    specs = []
    models = MODELS[:1] if quick else MODELS
    for m in models:
        specs.append(dict(name=f"{m}_holes", source=m, kind="geometry", noise=0.0))
    for m in models:
        specs.append(dict(name=f"{m}_holes_noise", source=m, kind="noise", noise=0.3))
    specs.append(dict(name="room_fragment_rgb_holes", source="room_fragment_rgb", kind="colour",
                      noise=0.0, orient="file"))
    if not quick:
        specs.append(dict(name="kinect_tabletop_rgb_holes", source="kinect_tabletop_rgb",
                          kind="colour", noise=0.0, orient="camera", rmin=0.01, rmax=0.03,
                          margin=0.01))
    specs.append(dict(name="bunny_photo_holes", source="bunny_photo", kind="colour", noise=0.0))
    if not quick:
        specs.append(dict(name="dragon_holes6", source="dragon", kind="speed", noise=0.0,
                          n_holes=6))
    # Donors (issue 6): holes in one half of a scan, the other half as donor.
    # ... and holes in a scan whose second, overlapping scan (resampled, another pose) is the
    # donor: the donor holds the missing surface itself.
    specs.append(dict(name="bunny_rescan_donor", source="bunny_closed", donor="rescan:bunny_closed",
                      kind="donor", noise=0.0))
    specs.append(dict(name="room_rescan_donor", source="room_fragment_rgb",
                      donor="rescan:room_fragment_rgb", kind="donor", noise=0.0, orient="file",
                      rmin=0.04, rmax=0.06))
    specs.append(dict(name="dragon_half_donor", source="dragon/0", donor="dragon/1",
                      kind="donor", noise=0.0, rmin=0.03, rmax=0.05))
    specs.append(dict(name="room_half_donor", source="room_fragment_rgb/0",
                      donor="room_fragment_rgb/1", kind="donor", noise=0.0, orient="file",
                      rmin=0.04, rmax=0.06))
    return specs


def detect_case_specs(quick):
    specs = [dict(name=f"{m}_intact", source=m, kind="closed") for m in
             (MODELS[:1] if quick else MODELS)]
    specs.append(dict(name="bunny_scan", source="bunny_scan", kind="real"))
    specs.append(dict(name="room_fragment_rgb", source="room_fragment_rgb", kind="open"))
    if not quick:
        specs.append(dict(name="kinect_tabletop_rgb", source="kinect_tabletop_rgb", kind="open"))
    return specs


class Bench:
    def __init__(self, a):
        self.a = a
        self.work = a.work
        self.cases_dir = os.path.join(a.work, "cases")
        self.runs_dir = os.path.join(a.work, "runs")
        self.out = a.out
        self.pics = os.path.join(a.out, "pictures")
        self.bin = a.scanmend
        self.log = os.path.join(a.work, "bench.log")
        self.sources = {}
        self.results = {"fill": [], "detect": [], "scaling": None, "pictures": {}}

    # ------------------------------------------------------------ sources
    def source(self, name):
        if name not in self.sources:
            data = self.a.data
            if name.startswith("rescan:"):  # a second scan of a model, in another pose
                model = name.split(":", 1)[1]
                self.sources[name] = cases.rescan_source(self.source(model), SEEDS[model] + 100)
            elif "/" in name:  # "model/side": one half of a model (donor cases)
                model, side = name.split("/")
                self.sources[name] = cases.half_source(self.source(model), int(side))
            elif name == "kinect_tabletop_rgb":
                self.sources[name] = cases.kinect_source(data)
            elif name == "bunny_photo":
                src = cases.load_source(data, "bunny_closed")
                src.rgb = cases.photo_texture(src)
                self.sources[name] = src
            else:
                self.sources[name] = cases.load_source(data, name)
        return self.sources[name]

    # ------------------------------------------------------------ scanmend
    def sm(self, *args, stats=None, outputs=(), timeout=600):
        for p in outputs:
            if os.path.exists(p):
                os.remove(p)
        cmd = [self.bin, *args] + (["--stats", stats] if stats else [])
        if not os.path.exists(self.bin):
            return {"cmd": cmd, "status": "not implemented (no binary)", "wall_s": None,
                    "peak_mb": None, "stats": None}
        subs = self.subcommands()
        if subs is not None and args[0] not in subs:
            return {"cmd": cmd, "status": f"not implemented (no `{args[0]}` subcommand)",
                    "wall_s": None, "peak_mb": None, "stats": None}
        return expect_outputs(run(cmd, stats, timeout, self.log), *outputs)

    def subcommands(self):
        """The subcommands `scanmend --help` lists (None if it lists none: old binary), read
        again whenever the binary changes (colleagues rebuild it during a run)."""
        try:
            mtime = os.path.getmtime(self.bin)
        except OSError:
            return None
        if getattr(self, "_subs_mtime", None) != mtime:
            r = run([self.bin, "--help"], timeout=30)
            subs, on = set(), False
            for line in (r.get("stdout") or "").splitlines():
                if line.strip().lower().startswith("subcommands"):
                    on = True
                elif on and line.startswith("  ") and line.split():
                    subs.add(line.split()[0])
            self._subs, self._subs_mtime = (subs or None), mtime
        return self._subs

    def peer(self, cmd, stats, outputs, timeout=900):
        for p in outputs:
            if os.path.exists(p):
                os.remove(p)
        return expect_outputs(run(cmd, stats, timeout, self.log), *outputs)

    # ------------------------------------------------------------ detection
    def detect_case(self, cdir, truth, name):
        xyz = plyio.read_ply(os.path.join(cdir, "input.ply")).xyz()
        rdir = os.path.join(self.runs_dir, name)
        os.makedirs(rdir, exist_ok=True)
        inp = os.path.join(cdir, "input.ply")
        rows = []
        for method in ("scanmend", "open3d_boundary"):
            if method != "scanmend" and "boundary" not in self.a.peers:
                continue
            hj = os.path.join(rdir, f"{method}_holes.json")
            st = os.path.join(rdir, f"{method}_detect_stats.json")
            if method == "scanmend":
                r = self.sm("detect", inp, "-o", hj, "--marked", os.path.join(rdir, "marked.ply"),
                            stats=st, outputs=[hj])
            else:
                r = self.peer([PY, os.path.join(PEERS, "o3d_boundary.py"), inp, "-o", hj,
                               "--stats", st], st, [hj])
            row = {"case": name, "kind": truth["kind"], "method": method, "run": slim(r)}
            if r["status"] == "ok":
                try:
                    row["metrics"] = metrics.detection_metrics(truth, json.load(open(hj)), xyz)
                except Exception as e:  # a malformed holes.json is a failure, not a crash
                    row["run"]["status"] = f"failed: bad holes.json ({e})"
            rows.append(row)
            log(f"detect {name:28s} {method:16s} {row['run']['status']}"
                + (f" R={fmt(row.get('metrics', {}).get('recall'))} "
                   f"P={fmt(row.get('metrics', {}).get('precision'))}" if "metrics" in row else ""))
        self.results["detect"] += rows

    # ------------------------------------------------------------ fill
    def fill_case(self, cdir, truth, spec):
        name = spec["name"]
        rdir = os.path.join(self.runs_dir, name)
        os.makedirs(rdir, exist_ok=True)
        inp = os.path.join(cdir, "input.ply")
        holes = os.path.join(cdir, "holes_truth.json")
        ply = plyio.read_ply(inp)
        in_xyz, in_rgb = ply.xyz(), ply.colors()
        npz = np.load(os.path.join(cdir, "truth.npz"))
        ctx = metrics.FillContext(truth, npz, in_xyz, in_rgb)
        rows = []

        def add(method, r, new=None, geometry=True):
            row = {"case": name, "kind": truth["kind"], "method": method, "run": slim(r)}
            if new is not None and r["status"] == "ok":
                row["holes"] = metrics.fill_metrics(ctx, *new, geometry=geometry)
            rows.append(row)
            allrow = next((h for h in row.get("holes", []) if h["hole"] == "all"), {})
            log(f"fill   {name:28s} {method:16s} {row['run']['status']} "
                f"dist={fmt(allrow.get('dist_mean'))} cov={fmt(allrow.get('coverage_miss'))} "
                f"dE={fmt(allrow.get('color_de'))} wall={fmt(r.get('wall_s'))}s")

        # scanmend fill on the true holes (the peers get the same holes); donor cases also
        # with the other half as donor, and no peers (the comparison is input-only vs donor).
        donor = os.path.join(cdir, "donor.ply") if spec.get("donor") else None
        # scanmend_smooth is scanmend's own fallback (--method smooth): the gap between it and
        # "scanmend" is what copying context adds, or costs, on each case.
        # scanmend_detected is what `scanmend fill INPUT` alone does: its own detection, then
        # the fill; its new points are scored against the true hole each lies in (holes it did
        # not find stay open, false ones add points outside every true hole). Points filling a
        # hole the source had before the punching (a real scan's own) are not scored: the case
        # has no true surface there (their count is the row's `source_hole_points`).
        variants = [("scanmend", ["--holes", holes])] + (
            [("scanmend_donor", ["--holes", holes, "--donor", donor])] if donor else
            [("scanmend_smooth", ["--holes", holes, "--method", "smooth"]),
             ("scanmend_detected", [])])
        for method, extra in variants:
            out = os.path.join(rdir, f"{method}_filled.ply")
            st = os.path.join(rdir, f"{method}_fill_stats.json")
            r = self.sm("fill", inp, "-o", out, *extra, "--report",
                        os.path.join(rdir, f"{method}_fill_report.json"), stats=st,
                        outputs=[out])
            new = None
            if r["status"] == "ok":
                new, problem = read_scanmend_fill(out, in_xyz)
                if problem:
                    r["status"] = "failed: " + problem
                elif method == "scanmend_detected":
                    hid = metrics.true_hole_of(truth, new[0])
                    keep = (hid >= 0) | ~metrics.in_source_hole(truth, new[0])
                    r["source_hole_points"] = int((~keep).sum())
                    new = (new[0][keep], None if new[1] is None else new[1][keep], hid[keep])
            add(method, r, new)
        if donor:
            self.results["fill"] += rows
            return rows

        # Screened Poisson
        peers = self.a.peers
        pout = os.path.join(rdir, "poisson_new.ply")
        pst = os.path.join(rdir, "poisson_stats.json")
        if "poisson" in peers:
            r = self.peer([PY, os.path.join(PEERS, "poisson_fill.py"), inp, holes, "-o", pout,
                           "--stats", pst, "--orient", truth.get("orient", "mesh"),
                           "--reference-normals", os.path.join(cdir, "mesh_normals.npy")], pst,
                          [pout])
            add("poisson", r, read_new(pout) if r["status"] == "ok" else None)

        # CGAL triangulate_refine_and_fair_hole
        cout = os.path.join(rdir, "cgal_new.ply")
        cst = os.path.join(rdir, "cgal_stats.json")
        htxt = os.path.join(rdir, "holes.txt")
        with open(htxt, "w") as f:
            for h in truth["holes"]:
                f.write("%d %.9g %.9g %.9g %.9g\n" % (h["id"], *h["center"], h["radius"]))
        if "cgal" not in peers:
            pass
        elif os.path.exists(self.a.cgal):
            r = self.peer([self.a.cgal, os.path.join(cdir, "mesh_holed.off"), htxt, cout, cst],
                          cst, [cout])
        else:
            r = {"status": "failed: CGAL peer not built", "wall_s": None, "peak_mb": None,
                 "stats": None, "cmd": [self.a.cgal]}
        if "cgal" in peers:
            add("cgal_fair", r, read_new(cout) if r["status"] == "ok" else None)

        if truth["has_color"] and "baselines" in peers:
            bn, bm = os.path.join(rdir, "base_nearest.ply"), os.path.join(rdir, "base_mean.ply")
            bst = os.path.join(rdir, "baseline_stats.json")
            r = self.peer([PY, os.path.join(PEERS, "colour_baselines.py"), inp, holes,
                           os.path.join(cdir, "truth.npz"), "--nearest", bn, "--mean", bm,
                           "--stats", bst], bst, [bn, bm])
            ok = r["status"] == "ok"
            add("rim_nearest_colour", r, read_new(bn) if ok else None, geometry=False)
            add("rim_mean_colour", r, read_new(bm) if ok else None, geometry=False)
        self.results["fill"] += rows
        return rows

    # ------------------------------------------------------------ pictures
    def render(self, src, png, size="256x192", **kw):
        tmp = png + ".tmp.png"
        # Shaded from depth: the inputs carry no normals and the fills do, and the panels of
        # one picture must be drawn alike.
        args = ["render", src, "-o", tmp, "--size", size, "--shade-from-depth"]
        if kw.get("holes"):
            args += ["--holes", kw["holes"]]
        if kw.get("view"):
            args += ["--view", kw["view"]]
        if kw.get("look_at") is not None:
            args += ["--look-at", ",".join("%.6g" % v for v in kw["look_at"]),
                     "--view-radius", "%.6g" % kw["radius"]]
        r = self.sm(*args, outputs=[tmp], timeout=120)
        if r["status"] != "ok":
            return {"file": None, "status": r["status"]}
        try:  # keep pictures small: JPEG
            from PIL import Image
            Image.open(tmp).convert("RGB").save(png, quality=75)
            os.remove(tmp)
        except Exception as e:
            return {"file": None, "status": f"failed: {e}"}
        return {"file": os.path.relpath(png, self.out), "status": "ok"}

    def pictures(self, name, cdir, truth, with_fill):
        rdir = os.path.join(self.runs_dir, name)
        os.makedirs(self.pics, exist_ok=True)
        inp = os.path.join(cdir, "input.ply")
        shj = os.path.join(rdir, "scanmend_holes.json")
        p = {"input": self.render(inp, os.path.join(self.pics, f"{name}_input.jpg")),
             "detected": self.render(inp, os.path.join(self.pics, f"{name}_detected.jpg"),
                                     holes=shj if os.path.exists(shj) else None)
             if os.path.exists(shj) else {"file": None, "status": "no scanmend detection"}}
        if with_fill:
            filled = os.path.join(rdir, "scanmend_filled.ply")
            p["result"] = (self.render(filled, os.path.join(self.pics, f"{name}_result.jpg"))
                           if os.path.exists(filled) else
                           {"file": None, "status": "no scanmend fill"})
            pmerged = os.path.join(rdir, "poisson_merged.ply")
            pnew = os.path.join(rdir, "poisson_new.ply")
            if os.path.exists(pnew):
                ply = plyio.read_ply(inp)
                nx, nrgb, nid = read_new(pnew)
                rgb = ply.colors()
                plyio.write_ply(pmerged, np.concatenate([ply.xyz(), nx]),
                                colors=None if rgb is None or nrgb is None else
                                np.concatenate([rgb, nrgb]),
                                extra={"hole_id": np.concatenate(
                                    [np.full(ply.n, -1, np.int32), nid.astype(np.int32)])})
            p["closeups"] = []
            for h in truth["holes"]:
                kw = dict(look_at=h["center"], radius=2.0 * h["radius"], size="128x128")
                hid = h["id"]
                p["closeups"].append({
                    "hole": hid,
                    "scanmend": self.render(filled, os.path.join(
                        self.pics, f"{name}_h{hid}_scanmend.jpg"), **kw)
                    if os.path.exists(filled) else {"file": None, "status": "no scanmend fill"},
                    "poisson": self.render(pmerged, os.path.join(
                        self.pics, f"{name}_h{hid}_poisson.jpg"), **kw)
                    if os.path.exists(pmerged) else {"file": None, "status": "no Poisson fill"}})
        if with_fill and name == README_CASE and truth["holes"]:
            p["before_after"] = self.before_after(inp, filled, pmerged, truth["holes"][0])
        self.results["pictures"][name] = p

    def before_after(self, inp, filled, pmerged, hole):
        """README picture: one hole before, filled by scanmend, filled by the Poisson peer."""
        kw = dict(look_at=hole["center"], radius=2.0 * hole["radius"], size="256x256")
        panels = [self.render(path, os.path.join(self.pics, f"readme_{tag}.jpg"), **kw)
                  for tag, path in (("input", inp), ("scanmend", filled), ("poisson", pmerged))]
        bad = [q["status"] for q in panels if not q.get("file")]
        if bad:
            return {"file": None, "status": "; ".join(bad)}
        from PIL import Image
        imgs = [Image.open(os.path.join(self.out, q["file"])) for q in panels]
        w, h = sum(i.width for i in imgs) + 8 * (len(imgs) - 1), max(i.height for i in imgs)
        sheet = Image.new("RGB", (w, h), (255, 255, 255))
        x = 0
        for i in imgs:
            sheet.paste(i, (x, 0))
            x += i.width + 8
        path = os.path.join(self.pics, "before_after.jpg")
        sheet.save(path, quality=80)
        for q in panels:
            os.remove(os.path.join(self.out, q["file"]))
        return {"file": os.path.relpath(path, self.out), "status": "ok",
                "case": README_CASE, "hole": hole["id"]}

    # ------------------------------------------------------------ scaling
    def scaling(self, sizes):
        sdir = os.path.join(self.work, "scaling")
        os.makedirs(sdir, exist_ok=True)
        rows = []
        for n in sizes:
            f = os.path.join(sdir, f"dragon_{n}.ply")
            truth = os.path.join(sdir, f"truth_holes_{n}.json")
            t0 = time.perf_counter()
            kept = cases.resample_mesh(os.path.join(self.a.data, "dragon.ply"), n, 7, f,
                                       n_holes=SCALING_HOLES, holes_out=truth)
            log(f"scaling: resampled {n} points ({kept} after punching {SCALING_HOLES} holes) "
                f"in {time.perf_counter() - t0:.1f}s")
            holes = os.path.join(sdir, f"holes_{n}.json")
            for cmd in ("info", "normals", "detect", "fill"):
                st = os.path.join(sdir, f"{cmd}_{n}_stats.json")
                outp = os.path.join(sdir, f"{cmd}_{n}.ply")
                if cmd == "info":
                    # Reading and the spacing only: the detect row times the detector.
                    r = self.sm("info", f, "--no-holes", stats=st, outputs=[st], timeout=300)
                elif cmd == "detect":
                    r = self.sm("detect", f, "-o", holes, stats=st, outputs=[holes], timeout=300)
                elif cmd == "fill":
                    # The true holes, so that every size fills the same six holes (and fill
                    # times its own stages, not a second detection).
                    r = self.sm("fill", f, "--holes", truth, "-o", outp, stats=st,
                                outputs=[outp], timeout=300)
                else:
                    r = self.sm(cmd, f, "-o", outp, stats=st, outputs=[outp], timeout=300)
                rows.append({"points": n, "command": cmd, "run": slim(r)})
                log(f"scaling {n:8d} {cmd:8s} {r['status']} wall={fmt(r.get('wall_s'))}")
                if os.path.exists(outp):
                    os.remove(outp)
            for p in (f, holes, truth):
                if os.path.exists(p):
                    os.remove(p)
            # The same surface with three small holes, filled on its true holes.
            fs = os.path.join(sdir, f"dragon_small_{n}.ply")
            truth_s = os.path.join(sdir, f"truth_small_holes_{n}.json")
            cases.resample_mesh(os.path.join(self.a.data, "dragon.ply"), n, 7, fs,
                                n_holes=SCALING_SMALL_HOLES, hole_radius=SCALING_SMALL_RADIUS,
                                holes_out=truth_s)
            st = os.path.join(sdir, f"fill_small_{n}_stats.json")
            outp = os.path.join(sdir, f"fill_small_{n}.ply")
            r = self.sm("fill", fs, "--holes", truth_s, "-o", outp, stats=st, outputs=[outp],
                        timeout=300)
            rows.append({"points": n, "command": "fill_small", "run": slim(r)})
            log(f"scaling {n:8d} fill_small {r['status']} wall={fmt(r.get('wall_s'))}")
            for p in (fs, truth_s, outp):
                if os.path.exists(p):
                    os.remove(p)
        fits = {}
        for cmd in ("info", "normals", "detect", "fill", "fill_small"):
            pts = [(r["points"], r["run"]["wall_s"]) for r in rows
                   if r["command"] == cmd and r["run"]["status"] == "ok"]
            if len(pts) >= 2:
                x, y = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
                fits[cmd] = float(np.polyfit(x, y, 1)[0])
        plot = report.scaling_plot(rows, os.path.join(self.out, "scaling.png"))
        self.results["scaling"] = {"rows": rows, "exponents": fits, "plot": plot,
                                   "timing": "wall clock of the whole process"}

    # ------------------------------------------------------------ main
    def go(self):
        a = self.a
        self.t_start = time.perf_counter()
        self.version = scanmend_version(self.bin)
        os.makedirs(self.cases_dir, exist_ok=True)
        os.makedirs(self.out, exist_ok=True)
        if os.path.exists(self.pics):
            shutil.rmtree(self.pics)
        open(self.log, "w").close()
        machine = machine_info()
        machine["loadavg_start"] = os.getloadavg()
        self.machine = machine
        only = a.only
        fill_specs = fill_case_specs(a.quick) if only in (None, "fill", "detect") else []
        det_specs = detect_case_specs(a.quick) if only in (None, "detect") else []
        built = {}
        for spec in fill_specs:
            if only == "detect" and spec["kind"] not in ("geometry", "noise"):
                continue
            cdir = os.path.join(self.cases_dir, spec["name"])
            t0 = time.perf_counter()
            src = self.source(spec["source"])
            truth = cases.build_fill_case(
                cdir, src, spec["name"], SEEDS[spec["source"]], n_holes=spec.get("n_holes", 4),
                noise=spec["noise"], kind=spec["kind"], rmin=spec.get("rmin", 0.02),
                rmax=spec.get("rmax", 0.07), orient=spec.get("orient", "mesh"),
                margin=spec.get("margin", 0.03))
            if spec.get("donor"):
                cases.write_source(os.path.join(cdir, "donor.ply"), self.source(spec["donor"]),
                                   f"scanmend benchmark donor {spec['donor']}")
            built[spec["name"]] = (cdir, truth, spec)
            log(f"case {spec['name']} built in {time.perf_counter() - t0:.1f}s "
                f"({truth['points']} points, s={truth['spacing']:.4g}, holes r/diag="
                + ",".join("%.3f" % (h["radius"] / truth["diag"]) for h in truth["holes"]) + ")")
        for spec in det_specs:
            cdir = os.path.join(self.cases_dir, spec["name"])
            truth = cases.build_real_case(cdir, self.source(spec["source"]), spec["name"],
                                          spec["kind"])
            built[spec["name"]] = (cdir, truth, spec)
            log(f"case {spec['name']} built ({len(truth['holes'])} scored true holes, "
                f"{len(truth['minor_holes'])} minor, "
                f"{len(truth.get('occlusion_loops', []))} occlusion outlines, "
                f"border {len(truth['border_rim'])} points)")
        self.sources.clear()
        self.case_info = {k: {kk: v[1][kk] for kk in ("name", "kind", "points", "spacing",
                                                       "diag", "has_color")} |
                          {"holes": [{"id": h["id"], "radius_over_diag": h["radius"] / v[1]["diag"],
                                      "radius_over_s": h["radius"] / v[1]["spacing"],
                                      "removed": h.get("removed"), "rim": len(h["rim"])}
                                     for h in v[1]["holes"]],
                           "minor_holes": len(v[1]["minor_holes"]),
                           "noise_sigma_over_s": v[1].get("noise_sigma_over_s", 0.0)}
                          for k, v in built.items()}
        for name, (cdir, truth, spec) in built.items():
            if only in (None, "detect") and spec["kind"] in ("geometry", "noise", "closed", "real",
                                                             "open"):
                self.detect_case(cdir, truth, name)
            if only in (None, "fill") and spec["kind"] in ("geometry", "noise", "colour", "speed",
                                                           "donor"):
                self.fill_case(cdir, truth, spec)
            self.write()
        if only in (None, "fill", "detect") and not a.no_pictures:
            for name, (cdir, truth, spec) in built.items():
                if name in ("bunny_closed_holes", "room_fragment_rgb_holes",
                            "kinect_tabletop_rgb_holes", "bunny_photo_holes"):
                    self.pictures(name, cdir, truth, with_fill=only != "detect")
                elif name in ("bunny_scan", "kinect_tabletop_rgb", "room_fragment_rgb"):
                    self.pictures(name, cdir, truth, with_fill=False)
        if only in (None, "scaling"):
            self.scaling([100_000, 437_000] if a.quick else
                         [100_000, 437_000, 1_000_000, 4_000_000])
        self.write(final=True)
        log(f"done in {time.perf_counter() - self.t_start:.0f}s: "
            f"{os.path.join(self.out, 'report.md')}")

    def write(self, final=False):
        """The report so far; rewritten after every case so an interrupted run leaves one."""
        m = dict(self.machine, loadavg_end=os.getloadavg())
        a = self.a
        doc = {"generated": datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC"),
               "mode": ("quick" if a.quick else "full") + (f", only {a.only}" if a.only else "")
               + ("" if final else ", INCOMPLETE (run still going or interrupted)"),
               "total_seconds": time.perf_counter() - self.t_start, "machine": m,
               "scanmend_binary": self.bin, "scanmend_version": self.version,
               "cases": self.case_info, "peers": report.peer_info(self.results),
               **self.results}
        report.write(doc, self.out)
        # Only the full benchmark into the repo's results rewrites the README's summary.
        if final and not a.only and not a.quick and \
                os.path.abspath(self.out) == os.path.join(REPO, "bench", "results"):
            report.update_readme(doc, os.path.join(REPO, "README.md"), self.out)


# ---------------------------------------------------------------- helpers
def fmt(v):
    return "-" if v is None else ("%.3g" % v)


def slim(r):
    out = {k: r.get(k) for k in ("status", "wall_s", "peak_mb", "stats", "cmd")}
    if "source_hole_points" in r:
        out["source_hole_points"] = r["source_hole_points"]
    return out


def read_new(path):
    p = plyio.read_ply(path)
    hid = p.vertex["hole_id"].astype(np.int64) if "hole_id" in p.vertex else np.zeros(p.n, int)
    return p.xyz(), p.colors(), hid


def read_scanmend_fill(path, in_xyz):
    """Checks the fill output contract; returns ((xyz, rgb, hole_id) of the new points, problem)."""
    p = plyio.read_ply(path)
    if "hole_id" not in p.vertex:
        return None, "output has no hole_id property"
    xyz = p.xyz()
    n = len(in_xyz)
    if p.n < n or not np.array_equal(xyz[:n].astype(np.float32), in_xyz.astype(np.float32)):
        return None, "input points not first, unchanged and in order"
    hid = p.vertex["hole_id"].astype(np.int64)
    if np.any(hid[:n] != -1):
        return None, "input points must have hole_id -1"
    rgb = p.colors()
    return (xyz[n:], None if rgb is None else rgb[n:], hid[n:]), None


def scanmend_version(binary):
    if not os.path.exists(binary):
        return None
    r = run([binary, "--version"], timeout=20)
    out = (r.get("stdout") or "").strip().splitlines()
    return out[0] if out else r.get("status")


def machine_info():
    cpu = "unknown"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = None
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal"):
                mem = int(line.split()[1]) / 1024 / 1024
    except OSError:
        pass
    import open3d
    import scipy
    return {"nproc": os.cpu_count(), "cpu": cpu, "mem_gb": mem, "os": platform.platform(),
            "python": platform.python_version(), "numpy": np.__version__,
            "scipy": scipy.__version__, "open3d": open3d.__version__}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="a subset: one closed model, 2 sizes")
    ap.add_argument("--only", choices=["detect", "fill", "scaling"])
    ap.add_argument("--work", default=os.path.join(REPO, "build-bench"))
    ap.add_argument("--out", default=os.path.join(REPO, "bench", "results"))
    ap.add_argument("--data", default=os.environ.get(
        "SCANMEND_DATA", os.path.join(REPO, "..", "shared", "data")))
    ap.add_argument("--scanmend", default=os.path.join(REPO, "build", "apps", "scanmend",
                                                       "scanmend"))
    ap.add_argument("--cgal", default=None)
    ap.add_argument("--no-pictures", action="store_true")
    ap.add_argument("--peers", default="poisson,cgal,baselines,boundary",
                    help="comma list of peers to run (development; a report needs them all)")
    a = ap.parse_args()
    a.work, a.out = os.path.abspath(a.work), os.path.abspath(a.out)
    a.peers = set(a.peers.split(","))
    if a.cgal is None:
        a.cgal = os.path.join(a.work, "cgal_fill", "cgal_fill")
    Bench(a).go()


if __name__ == "__main__":
    main()
