#!/usr/bin/env python3
"""Runs lot on every cloud of a data folder, judges each mesh with meshq.py, and writes a Markdown
table (the columns of ../shared/ANCHORS.md, peer "lot") plus a details table and a JSON file.
Standard library only; meshq runs as a subprocess under its venv's python. Entry point:
scripts/quality.sh, which builds lot and prepares the venv."""
import argparse
import datetime
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time

BIG_POINTS = 200_000  # --small skips clouds with more points than this
TRUTH_OVERRIDE = {  # clouds whose truth is another cloud's (see MANIFEST.md)
    "stanford_bunny_rawscans_362272": "stanford_bunny_35947_gt.ply",
    "igea_1M_sampled": "igea_134345_gt.ply",
}
DASH = "—"


def ply_vertex_count(path):
    with open(path, "rb") as f:
        for raw in f:
            toks = raw.decode("latin1").split()
            if toks[:2] == ["element", "vertex"]:
                return int(toks[2])
            if toks[:1] == ["end_header"]:
                break
    return -1


def run(cmd):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return p, time.perf_counter() - t0


def last_json(text):
    for line in reversed(text.strip().splitlines()):
        if line.startswith("{"):
            return json.loads(line)
    raise ValueError("no JSON object in the output")


def measure(a, name, cloud, truth, outdir):
    r = {"cloud": name, "points": ply_vertex_count(cloud), "truth": os.path.basename(truth) if truth else None}
    mesh = os.path.join(outdir, name + "_lot.ply")
    p, wall = run([a.lot, cloud, "-o", mesh, "-q", "--json"])
    r["lot_wall_s"] = round(wall, 3)
    if p.returncode != 0:
        r["error"] = "lot exit %d: %s" % (p.returncode, p.stderr.strip()[-300:])
        return r
    lj = last_json(p.stdout)
    secs = lj.get("seconds", {})
    r["lot_triangulate_s"] = round(sum(v for k, v in secs.items() if k not in ("read", "write", "total")), 3)
    r["lot"] = lj
    cmd = [a.python, a.meshq, mesh, "--points", cloud] + (["--truth", truth] if truth else []) + ["--json"]
    p, mwall = run(cmd)
    r["meshq_wall_s"] = round(mwall, 1)
    if p.returncode != 0:
        r["error"] = "meshq exit %d: %s" % (p.returncode, p.stderr.strip()[-300:])
        return r
    q = last_json(p.stdout)
    c, t, si, h = q["counts"], q["topology"], q["self_intersections"], q["holes"]
    r.update(
        faces=c["faces"],
        input_points=c["input_points"],
        input_points_distinct=c["input_points_distinct"],
        input_points_used=c["input_points_used"],
        input_points_used_fraction=c["input_points_used_fraction"],
        input_points_used_over_distinct=c["input_points_used"] / max(c["input_points_distinct"], 1),
        non_manifold_edges=t["non_manifold_edges"],
        non_manifold_vertices=t["non_manifold_vertices"],
        inconsistent_oriented_edges=t["inconsistent_oriented_edges"],
        boundary_loops=t["boundary_loops"],
        holes=h["holes"],
        truth_boundary_loops=h.get("truth_boundary_loops"),
        intersecting_pairs=si.get("intersecting_pairs"),
        intersecting_faces=si.get("intersecting_faces"),
        share_min_angle_lt_10deg=q["triangle_quality"]["share_min_angle_lt_10deg"],
        hausdorff=q["accuracy"]["hausdorff"] if "accuracy" in q else None,
        meshq_approximations=q.get("approximations"),
    )
    return r


def pct(x, nd=1):
    return DASH if x is None else "%.*f%%" % (nd, 100 * x)


def tables(rows):
    main = ["| cloud | peer | faces | pts used | non-manifold e/v | misoriented e | false holes "
            "| intersecting pairs | min∠<10° | Hausdorff |", "|---|---|---|---|---|---|---|---|---|---|"]
    det = ["| cloud | points | distinct | used / distinct | boundary loops | truth loops | holes "
           "| lot triangulate s | lot wall s | meshq s |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "faces" not in r:
            main.append("| %s | lot | FAILED: %s |%s" % (r["cloud"], r["error"].splitlines()[0][:120].replace("|", "/"),
                                                         " %s |" % DASH * 7))
            det.append("| %s | %d |%s %s | %s |" % (r["cloud"], r["points"], " %s |" % DASH * 6,
                                                   r.get("lot_wall_s", DASH), r.get("meshq_wall_s", DASH)))
            continue
        ip = r["intersecting_pairs"]
        ip = str(ip) if ip is not None else ("%s faces" % r["intersecting_faces"]
                                             if r["intersecting_faces"] is not None else DASH)
        main.append("| %s | lot | %d | %s | %d / %d | %d | %d | %s | %s | %s |" % (
            r["cloud"], r["faces"], pct(r["input_points_used_fraction"]), r["non_manifold_edges"],
            r["non_manifold_vertices"], r["inconsistent_oriented_edges"], r["holes"], ip,
            pct(r["share_min_angle_lt_10deg"]), pct(r["hausdorff"], 2)))
        tl = r["truth_boundary_loops"]
        det.append("| %s | %d | %d | %s | %d | %s | %d | %.3f | %.2f | %.1f |" % (
            r["cloud"], r["points"], r["input_points_distinct"], pct(r["input_points_used_over_distinct"]),
            r["boundary_loops"], DASH if tl is None else tl, r["holes"], r["lot_triangulate_s"],
            r["lot_wall_s"], r["meshq_wall_s"]))
    return "\n".join(main), "\n".join(det)


def machine():
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            m = re.search(r"^model name\s*:\s*(.+)$", f.read(), re.M)
            cpu = m.group(1).strip() if m else cpu
    except OSError:
        pass
    try:
        n = len(os.sched_getaffinity(0))
    except AttributeError:
        n = os.cpu_count()
    return n, cpu


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--lot", required=True)
    ap.add_argument("--python", required=True, help="the meshq venv's python")
    ap.add_argument("--meshq", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--md", required=True)
    ap.add_argument("--json", required=True)
    ap.add_argument("--clouds", help="comma-separated cloud names (without .ply)")
    ap.add_argument("--small", action="store_true", help="skip clouds with more than %d points" % BIG_POINTS)
    ap.add_argument("--keep-meshes", metavar="DIR", help="keep lot's meshes here")
    a = ap.parse_args()

    names = sorted(f[:-4] for f in os.listdir(a.data) if f.endswith(".ply") and not f.endswith("_gt.ply"))
    if a.clouds:
        want = [c.strip().removesuffix(".ply") for c in a.clouds.split(",") if c.strip()]
        unknown = [c for c in want if c not in names]
        if unknown:
            sys.exit("quality: unknown cloud(s) %s; available: %s" % (", ".join(unknown), ", ".join(names)))
        names = want
    sizes = {n: ply_vertex_count(os.path.join(a.data, n + ".ply")) for n in names}
    if a.small:
        names = [n for n in names if sizes[n] <= BIG_POINTS]
    names.sort(key=lambda n: sizes[n])
    if not names:
        sys.exit("quality: no clouds to measure")

    nproc, cpu = machine()
    ver = subprocess.run([a.lot, "--version"], stdout=subprocess.PIPE, text=True).stdout.strip().split("\n")[0]
    git = subprocess.run(["git", "-C", os.path.dirname(os.path.abspath(__file__)), "rev-parse", "--short", "HEAD"],
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    meta = {"date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"), "nproc": nproc,
            "cpu": cpu, "lot_version": ver, "lot_binary": os.path.abspath(a.lot),
            "git_commit": git.stdout.strip() if git.returncode == 0 else None}
    outdir = a.keep_meshes or tempfile.mkdtemp(prefix="lot-quality-")
    os.makedirs(outdir, exist_ok=True)
    rows, t0 = [], time.perf_counter()

    def write(final):
        meta["total_wall_s"] = round(time.perf_counter() - t0, 1)
        meta["complete"] = final
        main_t, det_t = tables(rows)
        md = ("# lot mesh quality\n\n%s; `nproc` = %d, CPU: %s; %s (%s), commit %s. Measured by "
              "`scripts/quality.sh` with `meshq.py --points CLOUD [--truth GT] --json`; columns as in "
              "`../shared/ANCHORS.md`. \"False holes\" are boundary loops the truth does not have (without a "
              "truth, every loop); Hausdorff is a fraction of the truth's bounding-box diagonal.\n\n%s\n\n"
              "Details: \"used / distinct\" is meshq's input_points_used / input_points_distinct (exactly "
              "distinct coordinates); lot triangulate = the sum of lot's `--json` stage times without read and "
              "write; lot wall = the whole CLI run. Whole run: %.0f s%s.\n\n%s\n" % (
                  meta["date"], nproc, cpu, ver, a.lot, meta["git_commit"] or "none", main_t,
                  meta["total_wall_s"], "" if final else " (INCOMPLETE)", det_t))
        with open(a.md, "w") as f:
            f.write(md)
        with open(a.json, "w") as f:
            json.dump({"meta": meta, "clouds": rows}, f, indent=1)
        return md

    try:
        for n in names:
            cloud = os.path.join(a.data, n + ".ply")
            gt = os.path.join(a.data, TRUTH_OVERRIDE.get(n, n + "_gt.ply"))
            print("quality: %s (%d points)..." % (n, sizes[n]), file=sys.stderr, flush=True)
            try:
                r = measure(a, n, cloud, gt if os.path.exists(gt) else None, outdir)
            except Exception as e:  # keep going: one bad cloud must not lose the others
                r = {"cloud": n, "points": sizes[n], "error": "%s: %s" % (type(e).__name__, e)}
            rows.append(r)
            print("quality: %s %s" % (n, "FAILED: " + r["error"] if "error" in r else
                                      "done (lot %.2f s, meshq %.1f s)" % (r["lot_wall_s"], r["meshq_wall_s"])),
                  file=sys.stderr, flush=True)
            write(False)
        sys.stdout.write(write(True))
    finally:
        if not a.keep_meshes:
            shutil.rmtree(outdir, ignore_errors=True)
    return 1 if any("error" in r for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
