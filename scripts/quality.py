#!/usr/bin/env python3
"""Runs lot on every cloud of a data folder, judges each mesh with meshq.py, and writes a Markdown
table (the columns of ../shared/ANCHORS.md, peer "lot") plus a details table and a JSON file.
With --peers, CGAL's advancing front and Open3D's and pymeshlab's ball pivoting run on the same
clouds (through bench/compare.py's runner) and are judged by the same meshq command, truth included.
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

# the peers' runner lives with the speed comparison; one copy of it, so both tables run the same commands
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bench"))
import compare  # noqa: E402

BIG_POINTS = 200_000  # --small skips clouds with more points than this
TRUTH_OVERRIDE = {  # clouds whose truth is another cloud's (see MANIFEST.md)
    "stanford_bunny_rawscans_362272": "stanford_bunny_35947_gt.ply",
    "igea_1M_sampled": "igea_134345_gt.ply",
}
DASH = "—"
LABEL = {"lot": "lot", "cgal": "cgal_afsr", "o3d": "o3d_bpa", "pml": "pml_bpa"}  # ../shared/ANCHORS.md's names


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
    r.update(judge(a, mesh, cloud, truth))
    return r


def judge(a, mesh, cloud, truth):
    """meshq on one mesh: the same command for lot and for every peer (--points, and --truth where
    the cloud has one), capped by --timeout. Returns the table's fields, or "error"."""
    cmd = [a.python, a.meshq, mesh, "--points", cloud] + (["--truth", truth] if truth else []) + ["--json"]
    p, mwall = run(["timeout", str(a.timeout)] + cmd)
    r = {"meshq_wall_s": round(mwall, 1)}
    if p.returncode == 124:
        r["error"] = "meshq timeout after %d s" % a.timeout
        return r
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


def measure_peer(a, peer, name, cloud, n, truth, outdir):
    """One peer on one cloud through bench/compare.py's runner (its own process under timeout and
    GNU time), then judged like lot. A peer that fails, times out or is skipped is recorded as such;
    meshq failing on its mesh is "meshq_error", so the peer's own figures (time, RSS) stay."""
    mesh = os.path.join(outdir, "%s_%s.ply" % (name, peer))
    try:
        r = compare.run_peer(a.runner, peer, cloud, n, mesh)
    except Exception as e:  # a peer printing no JSON line, say: a row for it, not a lost run
        return {"peer": peer, "error": "%s: %s" % (type(e).__name__, e)}
    if "error" not in r and "skipped" not in r:
        q = judge(a, mesh, cloud, truth)
        if "error" in q:
            q["meshq_error"] = q.pop("error")
        r.update(q)
    return r


def pct(x, nd=1):
    return DASH if x is None else "%.*f%%" % (nd, 100 * x)


def figures(r):
    """The main table's eight cells of one judged mesh, lot's or a peer's."""
    ip = r["intersecting_pairs"]
    ip = str(ip) if ip is not None else ("%s faces" % r["intersecting_faces"]
                                         if r["intersecting_faces"] is not None else DASH)
    return "%d | %s | %d / %d | %d | %d | %s | %s | %s" % (
        r["faces"], pct(r["input_points_used_fraction"]), r["non_manifold_edges"], r["non_manifold_vertices"],
        r["inconsistent_oriented_edges"], r["holes"], ip, pct(r["share_min_angle_lt_10deg"]), pct(r["hausdorff"], 2))


def why_not(pr):
    """What a peer's row says instead of figures: skipped, failed (timeout included), or meshq failed."""
    if "skipped" in pr:
        return "skipped: " + pr["skipped"]
    if "error" in pr:
        return "FAILED: " + pr["error"]
    return "FAILED: " + pr.get("meshq_error", "meshq ?")  # the message starts with "meshq"


def cell(text):
    return text.splitlines()[0][:120].replace("|", "/") if text else DASH


def tables(rows):
    main = ["| cloud | peer | faces | pts used | non-manifold e/v | misoriented e | false holes "
            "| intersecting pairs | min∠<10° | Hausdorff |", "|---|---|---|---|---|---|---|---|---|---|"]
    det = ["| cloud | points | distinct | used / distinct | boundary loops | truth loops | holes "
           "| lot triangulate s | lot wall s | meshq s |", "|---|---|---|---|---|---|---|---|---|---|"]
    # the peers' own figures; lot's are in det. Empty (and not printed) without --peers.
    runs = ["| cloud | peer | boundary loops | truth loops | false holes | normals s | reconstruct s | wall s "
            "| peak RSS MB | meshq s |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "faces" not in r:
            main.append("| %s | lot | FAILED: %s |%s" % (r["cloud"], cell(r["error"]), " %s |" % DASH * 7))
            det.append("| %s | %d |%s %s | %s |" % (r["cloud"], r["points"], " %s |" % DASH * 6,
                                                   r.get("lot_wall_s", DASH), r.get("meshq_wall_s", DASH)))
        else:
            main.append("| %s | lot | %s |" % (r["cloud"], figures(r)))
            tl = r["truth_boundary_loops"]
            det.append("| %s | %d | %d | %s | %d | %s | %d | %.3f | %.2f | %.1f |" % (
                r["cloud"], r["points"], r["input_points_distinct"], pct(r["input_points_used_over_distinct"]),
                r["boundary_loops"], DASH if tl is None else tl, r["holes"], r["lot_triangulate_s"],
                r["lot_wall_s"], r["meshq_wall_s"]))
        for pr in r.get("peers", []):
            pre = "| %s | %s |" % (r["cloud"], LABEL[pr["peer"]])
            rss = pr.get("peak_rss_bytes")
            timing = "%s | %s | %s | %s | %s |" % (
                "%.2f" % pr["normals_s"] if pr.get("normals_s") else DASH,
                "%.2f" % pr["reconstruct_s"] if "reconstruct_s" in pr else DASH,
                "%.1f" % pr["wall_s"] if "wall_s" in pr else DASH, DASH if rss is None else "%.0f" % (rss / 2**20),
                "%.1f" % pr["meshq_wall_s"] if "meshq_wall_s" in pr else DASH)
            if "faces" not in pr:
                main.append("%s %s |%s" % (pre, cell(why_not(pr)), " %s |" % DASH * 7))
                runs.append("%s %s | %s | %s | %s" % (pre, cell(why_not(pr)), DASH, DASH, timing))
                continue
            main.append("%s %s |" % (pre, figures(pr)))
            tl = pr["truth_boundary_loops"]
            runs.append("%s %d | %s | %d | %s" % (pre, pr["boundary_loops"], DASH if tl is None else tl, pr["holes"],
                                                  timing))
    return "\n".join(main), "\n".join(det), "\n".join(runs) if len(runs) > 2 else None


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
    ap.add_argument("--peers-md", help="where --peers writes its Markdown instead of --md (default: --md)")
    ap.add_argument("--peers-json", help="where --peers writes its JSON instead of --json (default: --json)")
    ap.add_argument("--clouds", help="comma-separated cloud names (without .ply)")
    ap.add_argument("--small", action="store_true", help="skip clouds with more than %d points" % BIG_POINTS)
    ap.add_argument("--keep-meshes", metavar="DIR", help="keep lot's (and the peers') meshes here")
    ap.add_argument("--peers", default="lot", help="comma-separated, of %s; lot always runs" % ",".join(compare.PEERS))
    ap.add_argument("--cgal", help="a built bench/cgal_afsr.cpp (needed for the peer cgal)")
    ap.add_argument("--peers-python", help="python of a venv with open3d and pymeshlab (peers o3d, pml)")
    ap.add_argument("--timeout", type=int, default=600, help="cap in seconds per peer run and per meshq run")
    ap.add_argument("--pml-max", type=compare.count, default=200_000,
                    help="skip pymeshlab above this many points (it grows quadratically)")
    a = ap.parse_args()

    peers = list(dict.fromkeys(p.strip() for p in a.peers.split(",") if p.strip() and p.strip() != "lot"))
    bad = [p for p in peers if p not in compare.PEERS]
    if bad:
        sys.exit("quality: unknown peer(s) %s; known: %s" % (", ".join(bad), ", ".join(compare.PEERS)))
    if "cgal" in peers and not a.cgal:
        sys.exit("quality: the peer cgal needs --cgal (scripts/quality.sh compiles it)")
    if set(peers) & {"o3d", "pml"} and not a.peers_python:
        sys.exit("quality: the peers o3d and pml need --peers-python (scripts/quality.sh passes PEERS_VENV's)")
    if peers:
        a.md, a.json = a.peers_md or a.md, a.peers_json or a.json
    # what bench/compare.py's run_peer reads; lot is never run through it here (see measure)
    a.runner = argparse.Namespace(lot=a.lot, cgal=a.cgal, peers_python=a.peers_python, timeout=a.timeout,
                                  root=os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                  peer_max=sys.maxsize, pml_max=a.pml_max)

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
    if peers:
        vers = compare.versions(a.lot, a.peers_python or sys.executable)
        meta.update(peers=peers, peer_versions={p: vers.get(p, "?") for p in peers}, timeout_s=a.timeout,
                    pml_max=a.pml_max, loadavg_start=compare.loadavg())
    outdir = a.keep_meshes or tempfile.mkdtemp(prefix="lot-quality-")
    os.makedirs(outdir, exist_ok=True)
    rows, t0 = [], time.perf_counter()

    def write(final):
        meta["total_wall_s"] = round(time.perf_counter() - t0, 1)
        meta["complete"] = final
        if peers:
            meta["loadavg_end"] = compare.loadavg()
        main_t, det_t, runs_t = tables(rows)
        md = (peers_preamble(meta) if peers else "# lot mesh quality\n\n") + (
              "%s; `nproc` = %d, CPU: %s; %s (%s), commit %s. Measured by "
              "`scripts/quality.sh` with `meshq.py --points CLOUD [--truth GT] --json`; columns as in "
              "`../shared/ANCHORS.md`. \"False holes\" are boundary loops the truth does not have (without a "
              "truth, every loop); Hausdorff is a fraction of the truth's bounding-box diagonal.\n\n%s\n\n"
              "Details: \"used / distinct\" is meshq's input_points_used / input_points_distinct (exactly "
              "distinct coordinates); lot triangulate = the sum of lot's `--json` stage times without read and "
              "write; lot wall = the whole CLI run. Whole run: %.0f s%s.\n\n%s\n" % (
                  meta["date"], nproc, cpu, ver, a.lot, meta["git_commit"] or "none", main_t,
                  meta["total_wall_s"], "" if final else " (INCOMPLETE)", det_t))
        if runs_t:
            md += ("\nThe peers' runs: normals s is Open3D's normal estimation and orientation (ball pivoting "
                   "needs normals; lot does not); reconstruct s is the tool's own timer; wall s and peak RSS are "
                   "the whole process (GNU time). Load average (1/5/15 min) %s at the start, %s at the end: "
                   "the machine is shared, so times are indicative; `bench/compare.md` is the speed "
                   "comparison.\n\n%s\n" % (meta["loadavg_start"], meta["loadavg_end"], runs_t))
        with open(a.md, "w") as f:
            f.write(md)
        with open(a.json, "w") as f:
            json.dump({"meta": meta, "clouds": rows}, f, indent=1)
        return md

    try:
        for n in names:
            cloud = os.path.join(a.data, n + ".ply")
            gt = os.path.join(a.data, TRUTH_OVERRIDE.get(n, n + "_gt.ply"))
            gt = gt if os.path.exists(gt) else None
            print("quality: %s (%d points)..." % (n, sizes[n]), file=sys.stderr, flush=True)
            try:
                r = measure(a, n, cloud, gt, outdir)
            except Exception as e:  # keep going: one bad cloud must not lose the others
                r = {"cloud": n, "points": sizes[n], "error": "%s: %s" % (type(e).__name__, e)}
            rows.append(r)
            print("quality: %s %s" % (n, "FAILED: " + r["error"] if "error" in r else
                                      "done (lot %.2f s, meshq %.1f s)" % (r["lot_wall_s"], r["meshq_wall_s"])),
                  file=sys.stderr, flush=True)
            write(False)
            for peer in peers:
                print("quality: %s: %s..." % (n, peer), file=sys.stderr, flush=True)
                pr = measure_peer(a, peer, n, cloud, sizes[n], gt, outdir)
                r.setdefault("peers", []).append(pr)
                print("quality: %s: %s %s" % (n, peer, "done (%.1f s, meshq %.1f s)" % (
                    pr["wall_s"], pr["meshq_wall_s"]) if "faces" in pr else why_not(pr)), file=sys.stderr, flush=True)
                write(False)
        sys.stdout.write(write(True))
    finally:
        if not a.keep_meshes:
            shutil.rmtree(outdir, ignore_errors=True)
    # a peer's failure is a result (its row says so); only lot's own failure fails the run
    return 1 if any("error" in r for r in rows) else 0


def peers_preamble(meta):
    """Title and the peers' settings, for a --peers run: what ran, at which version, with what caps."""
    how = {"cgal": "advancing front with its defaults (`bench/cgal_afsr.cpp`)",
           "o3d": "ball pivoting; normals estimated (KNN 30) and oriented (consistent tangent plane, k 30); "
                  "radii 1.5/3/6 × the mean nearest-neighbour spacing",
           "pml": "ball pivoting with its automatic radius; skipped above %s points (it grows quadratically)"
                  % "{:,}".format(meta["pml_max"])}
    lines = "".join("- %s (%s): %s\n" % (LABEL[p], meta["peer_versions"][p], how[p]) for p in meta["peers"])
    return ("# lot beside the peers: mesh quality\n\nEvery tool on the same clouds in one run, every mesh judged "
            "by the same meshq command as lot's. Peers (`bench/peers.py`, through `bench/compare.py`'s "
            "runner; cap %d s per run and per meshq):\n\n%s\n" % (meta["timeout_s"], lines))


if __name__ == "__main__":
    sys.exit(main())
