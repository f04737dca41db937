#!/usr/bin/env python3
"""Driver of bench/compare.sh (which builds the tools and prepares the venvs): runs every peer on
every input, one process each under `timeout` and `/usr/bin/time -v`, judges each mesh with
meshq.py, and writes PREFIX.md (tables with date, machine and ratios) and PREFIX.json.
Standard library only. The files are rewritten after every run, so an interrupted run keeps what
it measured (marked INCOMPLETE)."""
import argparse
import datetime
import json
import os
import platform
import re
import subprocess
import sys
import time

DASH = "—"
PEERS = {
    "lot": "lot (defaults, all cores)",
    "cgal": "CGAL advancing front (defaults)",
    "o3d": "Open3D ball pivoting (+ normals)",
    "pml": "pymeshlab ball pivoting (auto radius)",
}


def count(s):
    s = s.strip().lower().replace("_", "")
    mul = 1_000_000 if s.endswith("m") else 1_000 if s.endswith("k") else 1
    return int(float(s.rstrip("mk")) * mul)


def label(n):
    return "%dM" % (n // 10**6) if n % 10**6 == 0 else "%dk" % (n // 1000) if n % 1000 == 0 else str(n)


def ply_vertex_count(path):
    with open(path, "rb") as f:
        for raw in f:
            t = raw.decode("latin1").split()
            if t[:2] == ["element", "vertex"]:
                return int(t[2])
            if t[:1] == ["end_header"]:
                break
    return -1


def last_json(text):
    for line in reversed(text.strip().splitlines()):
        if line.startswith("{"):
            return json.loads(line)
    raise ValueError("no JSON line in the output")


def timed(cmd, cap, tfile):
    """Runs cmd under timeout and GNU time; returns (proc, wall_s, peak_rss_bytes or None)."""
    t0 = time.perf_counter()
    p = subprocess.run(["timeout", "-k", "10", str(cap), "/usr/bin/time", "-v", "-o", tfile] + cmd,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    rss = None
    try:
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(tfile).read())
        rss = int(m.group(1)) * 1024 if m else None
    except OSError:
        pass
    return p, wall, rss


def loadavg():
    try:
        return " ".join(open("/proc/loadavg").read().split()[:3])
    except OSError:
        return "?"


def machine():
    cpu = platform.machine()
    try:
        cpu = re.search(r"^model name\s*:\s*(.+)$", open("/proc/cpuinfo").read(), re.M).group(1).strip()
    except Exception:
        pass
    mem = next((int(l.split()[1]) for l in open("/proc/meminfo") if l.startswith("MemTotal")), 0)
    return "%s, %d cores, %.1f GB RAM, %s" % (cpu, os.cpu_count(), mem / 2**20, platform.platform())


def versions(lot, peers_python):
    """Each peer's version string (also used by scripts/quality.py); what cannot be asked stays out."""
    vers = {}
    try:
        vers["lot"] = subprocess.run([lot, "--version"], stdout=subprocess.PIPE, text=True).stdout.split("\n")[0]
        vers["cgal"] = "CGAL " + subprocess.run(["dpkg-query", "-W", "-f", "${Version}", "libcgal-dev"],
                                                stdout=subprocess.PIPE, text=True).stdout
        vv = subprocess.run([peers_python, "-c", "import open3d, pymeshlab, importlib.metadata as m; "
                             "print(open3d.__version__, m.version('pymeshlab'))"],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True).stdout.split()
        vers["o3d"], vers["pml"] = ("Open3D " + vv[0], "pymeshlab " + vv[1]) if len(vv) == 2 else ("?", "?")
    except Exception:
        pass
    return vers


def run_peer(a, peer, cloud, n, mesh):
    """One peer on one cloud, in its own process; a (also used by scripts/quality.py) needs lot,
    cgal, peers_python, root, timeout, peer_max and pml_max. A peer that fails, times out or is
    skipped is not an exception: the returned dict says "error" or "skipped"."""
    r = {"peer": peer}
    if peer != "lot" and n > a.peer_max:
        r["skipped"] = "above --peer-max %d" % a.peer_max
        return r
    if peer == "pml" and n > a.pml_max:
        r["skipped"] = "above --pml-max %d (quadratic)" % a.pml_max
        return r
    cmd = {
        "lot": [a.lot, cloud, "-o", mesh, "-q", "--json"],
        "cgal": [a.cgal, cloud, mesh],
        "o3d": [a.peers_python, os.path.join(a.root, "bench", "peers.py"), "o3d", cloud, mesh],
        "pml": [a.peers_python, os.path.join(a.root, "bench", "peers.py"), "pml", cloud, mesh],
    }[peer]
    if os.path.exists(mesh):
        os.remove(mesh)
    p, wall, rss = timed(cmd, a.timeout, mesh + ".time")
    r.update(wall_s=round(wall, 3), peak_rss_bytes=rss)
    if p.returncode == 124 or p.returncode == 137:
        r["error"] = "timeout after %d s" % a.timeout
        return r
    if p.returncode != 0:
        r["error"] = "exit %d: %s" % (p.returncode, (p.stderr.strip().splitlines() or [""])[-1][:200])
        return r
    j = last_json(p.stdout)
    if peer == "lot":
        secs = j["seconds"]
        r["reconstruct_s"] = sum(v for k, v in secs.items() if k not in ("read", "write", "total"))
        r["normals_s"] = 0.0
        r["stages"] = secs
        r["threads"] = os.cpu_count()
    else:
        r["reconstruct_s"] = j["reconstruct_s"]
        r["normals_s"] = j.get("normals_s", 0.0)
        r["threads"] = 1 if peer != "o3d" else "1 (normals: all)"
    r["total_s"] = r["reconstruct_s"] + r["normals_s"]
    r["tool"] = j
    return r


def judge(a, r, cloud, mesh):
    if a.no_meshq or "error" in r or "skipped" in r:
        return
    t0 = time.perf_counter()
    p = subprocess.run(["timeout", str(a.timeout), a.meshq_python, a.meshq, mesh, "--points", cloud, "--json"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    r["meshq_s"] = round(time.perf_counter() - t0, 1)
    if p.returncode != 0:
        r["meshq_error"] = "meshq exit %d: %s" % (p.returncode, (p.stderr.strip().splitlines() or [""])[-1][:200])
        return
    q = last_json(p.stdout)
    c, t, si = q["counts"], q["topology"], q["self_intersections"]
    r["quality"] = dict(
        faces=c["faces"], used=c["input_points_used_fraction"],
        nm_edges=t["non_manifold_edges"], nm_vertices=t["non_manifold_vertices"],
        misoriented=t["inconsistent_oriented_edges"], loops=t["boundary_loops"],
        pairs=si.get("intersecting_pairs"), faces_x=si.get("intersecting_faces"),
        min_lt10=q["triangle_quality"]["share_min_angle_lt_10deg"])


def tables(inputs, rows):
    tt = ["| input | points | peer | threads | normals s | reconstruct s | total s | × lot | wall s (process) "
          "| peak RSS MB | B/point |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    qt = ["| input | peer | faces | pts used | non-manifold e/v | misoriented e | boundary loops "
          "| intersecting pairs | min∠<10° | meshq s |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, n in inputs:
        mine = [r for r in rows if r["input"] == name]
        lot = next((r for r in mine if r["peer"] == "lot" and "total_s" in r), None)
        for r in mine:
            pre = "| %s | %s | %s |" % (name, "{:,}".format(n), r["peer"])
            if "skipped" in r or "error" in r:
                tt.append(pre + " %s |%s %s | — | — |" % (
                    "skipped: " + r["skipped"] if "skipped" in r else "FAILED: " + r["error"], " — |" * 4,
                    "%.0f" % r["wall_s"] if "wall_s" in r else DASH))
                continue
            ratio = (r["total_s"] / lot["total_s"]) if lot and lot["total_s"] > 0 else None
            rss = r.get("peak_rss_bytes")
            tt.append(pre + " %s | %s | %.2f | %.2f | %s | %.2f | %s | %s |" % (
                r["threads"], DASH if not r["normals_s"] else "%.2f" % r["normals_s"], r["reconstruct_s"],
                r["total_s"], DASH if ratio is None else "%.2f×" % ratio, r["wall_s"],
                DASH if rss is None else "%.0f" % (rss / 2**20), DASH if rss is None else "%.0f" % (rss / n)))
            q = r.get("quality")
            if q:
                ip = str(q["pairs"]) if q["pairs"] is not None else (
                    "%s faces" % q["faces_x"] if q["faces_x"] is not None else DASH)
                qt.append("| %s | %s | %d | %.1f%% | %d / %d | %d | %d | %s | %.1f%% | %s |" % (
                    name, r["peer"], q["faces"], 100 * q["used"], q["nm_edges"], q["nm_vertices"], q["misoriented"],
                    q["loops"], ip, 100 * q["min_lt10"], r.get("meshq_s", DASH)))
            elif "meshq_error" in r:
                qt.append("| %s | %s | %s |%s" % (name, r["peer"], r["meshq_error"], " — |" * 7))
    return "\n".join(tt), "\n".join(qt)


def render(out, meta, rows, peers, final):
    tt, qt = tables([tuple(x) for x in meta["inputs"]], rows)
    vers = meta.get("versions", {})
    md = ("# lot beside the peers\n\n%s%s — %s; lot commit %s; %s.\n\nWritten by `bench/compare.sh` in one run, "
          "same inputs for everyone (sphere_N: N uniform random points on the unit sphere, seed 1). "
          "**reconstruct s** is each tool's own timer around the reconstruction (file I/O excluded; lot: the "
          "sum of its `--json` stage times); **normals s** is Open3D's normal estimation and orientation, which "
          "ball pivoting needs and lot does not; **total s** = normals + reconstruct, and **× lot** = total / "
          "lot's total on the same input (above 1: lot is faster). Wall s and peak RSS are the whole process "
          "(GNU time), so they include reading and writing the files and, for the Python peers, the interpreter "
          "and libraries. lot uses all cores; CGAL, pymeshlab and Open3D's ball pivoting run on one. "
          "Cap per run: %d s.\n\n## Time and memory\n\n%s\n\n## Quality (meshq.py --points CLOUD)\n\n%s\n\n"
          "Whole run: %.0f s; load average (1/5/15 min) %s at the start, %s at the end (the machine is shared: "
          "other jobs inflate times).\n") % (
        meta["date"], "" if final else " (INCOMPLETE)", meta["machine"], meta["commit"],
        ", ".join(vers.get(p, p) for p in peers), meta["timeout_s"], tt, qt, meta.get("total_wall_s", 0),
        meta.get("loadavg_start", "?"), meta.get("loadavg_end", "?"))
    open(out + ".md", "w").write(md)
    json.dump({"meta": meta, "runs": rows}, open(out + ".json", "w"), indent=1)
    return md


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    for k in ("lot", "gen", "cgal", "peers-python", "meshq-python", "meshq", "data", "work", "root"):
        ap.add_argument("--" + k)
    ap.add_argument("--sizes", default="100k,1M")
    ap.add_argument("--files", default="igea_1M_sampled")
    ap.add_argument("--peers", default="lot,cgal,o3d,pml")
    ap.add_argument("--timeout", type=int, default=600)
    ap.add_argument("--pml-max", type=count, default=200_000)
    ap.add_argument("--peer-max", type=count, default=3_000_000)
    ap.add_argument("--no-meshq", action="store_true")
    ap.add_argument("--out", default=None, help="output prefix (default ROOT/bench/compare)")
    ap.add_argument("--rerender", action="store_true", help="only rewrite PREFIX.md from PREFIX.json")
    a = ap.parse_args()
    if not a.root:
        a.root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    missing = [k for k in ("lot", "gen", "cgal", "peers_python", "meshq_python", "meshq", "data", "work")
               if not getattr(a, k)]
    if missing and not a.rerender:
        sys.exit("compare.py: missing --%s (run bench/compare.sh)" % ", --".join(m.replace("_", "-") for m in missing))
    out = a.out or os.path.join(a.root, "bench", "compare")
    peers = [p.strip() for p in a.peers.split(",") if p.strip()]
    bad = [p for p in peers if p not in PEERS]
    if bad:
        sys.exit("compare: unknown peer(s) %s; known: %s" % (bad, ", ".join(PEERS)))

    if a.rerender:
        j = json.load(open(out + ".json"))
        meta, rows = j["meta"], j["runs"]
        if "inputs" not in meta:  # files written before meta had them
            names = list(dict.fromkeys(r["input"] for r in rows))
            pts = {r["input"]: r["tool"]["points"] for r in rows if r.get("peer") == "lot" and "tool" in r}
            meta["inputs"] = [[nm, pts.get(nm, 0)] for nm in names]
        render(out, meta, rows, peers, True)
        return

    inputs = []
    for s in [s for s in a.sizes.split(",") if s.strip()]:
        n = count(s)
        path = os.path.join(a.work, "sphere_%s.ply" % label(n))
        if not os.path.exists(path) or ply_vertex_count(path) != n:
            subprocess.run([a.gen, "gen", "sphere", str(n), "--seed", "1", "-o", path], check=True)
        inputs.append(("sphere_%s" % label(n), path))
    for f in [f.strip() for f in a.files.split(",") if f.strip()]:
        inputs.append((f, os.path.join(a.data, f + ".ply")))
    sized = [(name, ply_vertex_count(p)) for name, p in inputs]

    git = lambda *g: subprocess.run(["git", "-C", a.root, *g], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                    text=True, env=dict(os.environ, GIT_OPTIONAL_LOCKS="0")).stdout.strip()
    commit = (git("rev-parse", "--short", "HEAD") or "none") + (
        " (+ uncommitted changes)" if git("status", "--porcelain", "--untracked-files=no") else "")
    meta = dict(date=datetime.datetime.now().astimezone().isoformat(timespec="seconds"), machine=machine(),
                commit=commit, versions=versions(a.lot, a.peers_python), timeout_s=a.timeout,
                loadavg_start=loadavg())
    rows, t0 = [], time.perf_counter()

    meta["inputs"] = sized

    def write(final):
        meta["total_wall_s"] = round(time.perf_counter() - t0, 1)
        meta["loadavg_end"] = loadavg()
        return render(out, meta, rows, peers, final)

    for (name, path), (_, n) in zip(inputs, sized):
        for peer in peers:
            print("compare: %s (%d points): %s ..." % (name, n, peer), file=sys.stderr, flush=True)
            mesh = os.path.join(a.work, "%s_%s.ply" % (name, peer))
            r = run_peer(a, peer, path, n, mesh)
            r["input"] = name
            rows.append(r)
            write(False)
            judge(a, r, path, mesh)
            print("compare:   %s" % json.dumps({k: r.get(k) for k in ("total_s", "wall_s", "peak_rss_bytes",
                  "error", "skipped", "quality")}), file=sys.stderr, flush=True)
            write(False)
    print(write(True))


if __name__ == "__main__":
    main()
