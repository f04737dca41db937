#!/usr/bin/env python3
"""Ball-pivoting peers for bench/compare.sh, one reconstruction per process (so /usr/bin/time's
peak RSS is that run's):

    peers.py o3d IN.ply OUT.ply     Open3D: normals estimated (KNN 30) and oriented
                                    (consistent tangent plane, k 30), then ball pivoting with radii
                                    1.5, 3, 6 x the mean nearest-neighbour spacing
    peers.py pml IN.ply OUT.ply     pymeshlab: ball pivoting with its automatic radius

Prints one JSON line: points, faces, read_s, normals_s (Open3D), reconstruct_s, write_s."""
import json
import sys
import time


def o3d_bpa(src, dst):
    import numpy as np
    import open3d as o3d
    t0 = time.perf_counter()
    pcd = o3d.io.read_point_cloud(src)
    read_s = time.perf_counter() - t0
    t1 = time.perf_counter()
    pcd.estimate_normals(search_param=o3d.geometry.KDTreeSearchParamKNN(knn=30))
    pcd.orient_normals_consistent_tangent_plane(30)
    normals_s = time.perf_counter() - t1
    t2 = time.perf_counter()
    spacing = float(np.mean(pcd.compute_nearest_neighbor_distance()))
    radii = o3d.utility.DoubleVector([1.5 * spacing, 3 * spacing, 6 * spacing])
    mesh = o3d.geometry.TriangleMesh.create_from_point_cloud_ball_pivoting(pcd, radii)
    rec_s = time.perf_counter() - t2
    t3 = time.perf_counter()
    o3d.io.write_triangle_mesh(dst, mesh, write_ascii=False, write_vertex_normals=False)
    return dict(points=len(pcd.points), faces=len(mesh.triangles), read_s=read_s, normals_s=normals_s,
                reconstruct_s=rec_s, write_s=time.perf_counter() - t3, spacing=spacing)


def pml_bpa(src, dst):
    import pymeshlab
    t0 = time.perf_counter()
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(src)
    n = ms.current_mesh().vertex_number()
    read_s = time.perf_counter() - t0
    t1 = time.perf_counter()
    ms.generate_surface_reconstruction_ball_pivoting()
    rec_s = time.perf_counter() - t1
    t2 = time.perf_counter()
    faces = ms.current_mesh().face_number()
    ms.save_current_mesh(dst, binary=True, save_vertex_normal=False, save_vertex_color=False)
    return dict(points=n, faces=faces, read_s=read_s, normals_s=0.0, reconstruct_s=rec_s,
                write_s=time.perf_counter() - t2)


if __name__ == "__main__":
    if len(sys.argv) != 4 or sys.argv[1] not in ("o3d", "pml"):
        sys.exit(__doc__)
    r = (o3d_bpa if sys.argv[1] == "o3d" else pml_bpa)(sys.argv[2], sys.argv[3])
    print(json.dumps(r))
