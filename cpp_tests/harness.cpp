// The OpenMesh judge: triangulates clouds through the C ABI (via lot.hpp) and rebuilds every
// mesh in an OpenMesh TriMesh, whose add_face refuses complex edges and non-manifold vertices.
//
//   lot_harness cloud FILE.ply   one cloud from disk (strided float buffer, read in place)
//   lot_harness generated        synthetic clouds (grid, sphere, tube, torus, duplicates, far away)
//   lot_harness cancel           cancelling from the callback at every stage
//   lot_harness progress         the callback contract (fractions, stage names, gaps)
//   lot_harness errors           NULL / NaN / too few points / bad parameters, with details
//   lot_harness threads [FILES]  8 threads triangulating different clouds at once == serial
//
// Prints "N passed, M failed" and exits non-zero when anything failed.

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "lot.hpp"
#include "ply.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

namespace {

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<>;
using Clock = std::chrono::steady_clock;

int passed = 0;
int failed = 0;

void check(bool ok, const std::string &what) {
    if (ok) {
        ++passed;
    } else {
        ++failed;
        std::cerr << "FAILED: " << what << '\n';
    }
}

/// A cloud in memory: packed float x y z.
struct Points {
    std::string name;
    std::vector<float> xyz;
    std::size_t size() const { return xyz.size() / 3; }
    void add(double x, double y, double z) {
        xyz.push_back(static_cast<float>(x));
        xyz.push_back(static_cast<float>(y));
        xyz.push_back(static_cast<float>(z));
    }
};

/// Deterministic pseudo-random numbers in [0, 1) (no dependence on the standard library's
/// distributions, which differ between implementations).
struct Lcg {
    std::uint64_t state;
    double next() {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>(state >> 11) / 9007199254740992.0;
    }
};

Points grid(int w, int h) {
    Points p{"grid_" + std::to_string(w) + "x" + std::to_string(h), {}};
    for (int i = 0; i < w * h; ++i) p.add(i % w, i / w, 0.0);
    return p;
}

Points fibonacci_sphere(int n) {
    Points p{"sphere_" + std::to_string(n), {}};
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double z = 1.0 - 2.0 * (i + 0.5) / n;
        const double r = std::sqrt(1.0 - z * z);
        p.add(r * std::cos(golden * i), r * std::sin(golden * i), z);
    }
    return p;
}

/// An open cylinder (two boundary loops), rows staggered.
Points tube(int around, int rows) {
    Points p{"tube_" + std::to_string(around) + "x" + std::to_string(rows), {}};
    const double step = 2.0 * M_PI / around;
    for (int r = 0; r < rows; ++r)
        for (int a = 0; a < around; ++a) {
            const double t = (a + 0.5 * (r % 2)) * step;
            p.add(std::cos(t), std::sin(t), r * step * 0.9);
        }
    return p;
}

Points torus(int u_n, int v_n) {
    Points p{"torus_" + std::to_string(u_n) + "x" + std::to_string(v_n), {}};
    for (int i = 0; i < u_n; ++i)
        for (int j = 0; j < v_n; ++j) {
            const double u = 2.0 * M_PI * (i + 0.5 * (j % 2)) / u_n, v = 2.0 * M_PI * j / v_n;
            p.add((2.0 + 0.7 * std::cos(v)) * std::cos(u), (2.0 + 0.7 * std::cos(v)) * std::sin(u), 0.7 * std::sin(v));
        }
    return p;
}

/// A gently curved, jittered height field (irregular spacing, one boundary loop).
Points noisy_patch(int n, std::uint64_t seed) {
    Points p{"noisy_patch_" + std::to_string(n), {}};
    Lcg rng{seed};
    const int side = static_cast<int>(std::sqrt(static_cast<double>(n)));
    for (int i = 0; i < side * side; ++i) {
        const double x = i % side + 0.3 * (rng.next() - 0.5), y = i / side + 0.3 * (rng.next() - 0.5);
        p.add(x, y, 0.05 * ((x - side / 2.0) * (x - side / 2.0) + (y - side / 2.0) * (y - side / 2.0)) / side);
    }
    return p;
}

/// Every point of a grid twice: the second copies must come back as duplicates.
Points doubled_grid(int w, int h) {
    Points g = grid(w, h);
    Points p{"doubled_" + g.name, g.xyz};
    p.xyz.insert(p.xyz.end(), g.xyz.begin(), g.xyz.end());
    return p;
}

std::vector<Points> generated_clouds() {
    return {grid(10, 10), grid(37, 23), fibonacci_sphere(2000), tube(40, 30), torus(60, 24),
            noisy_patch(2500, 7), doubled_grid(12, 12)};
}

/// Captures OpenMesh's error stream while alive (add_face reports "complex edge" and
/// "complex vertex" there).
class OmerrCapture {
public:
    OmerrCapture() { omerr().connect(buffer_); }
    ~OmerrCapture() { omerr().disconnect(buffer_); }
    OmerrCapture(const OmerrCapture &) = delete;
    OmerrCapture &operator=(const OmerrCapture &) = delete;
    std::string text() {
        omerr().flush();
        return buffer_.str();
    }

private:
    std::ostringstream buffer_;
};

/// Boundary loops of an OpenMesh mesh, counted by walking boundary halfedges.
std::size_t boundary_loops(const TriMesh &mesh) {
    std::vector<bool> seen(mesh.n_halfedges(), false);
    std::size_t loops = 0;
    for (auto he : mesh.halfedges()) {
        if (!mesh.is_boundary(he) || seen[he.idx()]) continue;
        ++loops;
        auto h = he;
        std::size_t guard = 0;
        do {
            seen[h.idx()] = true;
            h = mesh.next_halfedge_handle(h);
        } while (h != he && ++guard <= mesh.n_halfedges());
    }
    return loops;
}

/// Edge-connected components of the faces.
std::size_t components(const TriMesh &mesh) {
    std::vector<int> label(mesh.n_faces(), -1);
    std::size_t count = 0;
    std::vector<TriMesh::FaceHandle> stack;
    for (auto f : mesh.faces()) {
        if (label[f.idx()] >= 0) continue;
        label[f.idx()] = static_cast<int>(count);
        stack.push_back(f);
        while (!stack.empty()) {
            auto g = stack.back();
            stack.pop_back();
            for (auto nb : mesh.ff_range(g))
                if (label[nb.idx()] < 0) {
                    label[nb.idx()] = static_cast<int>(count);
                    stack.push_back(nb);
                }
        }
        ++count;
    }
    return count;
}

/// Rebuilds `mesh` in OpenMesh and judges it; returns the number of rejected faces.
std::size_t judge(const std::string &name, const lot::Mesh &mesh, std::size_t n_points,
                  const std::function<void(std::size_t, float[3])> &point) {
    const std::string tag = "[" + name + "] ";
    const lot_summary s = mesh.summary();
    TriMesh om;
    std::vector<TriMesh::VertexHandle> vh(n_points);
    for (std::size_t i = 0; i < n_points; ++i) {
        float p[3];
        point(i, p);
        vh[i] = om.add_vertex(TriMesh::Point(p[0], p[1], p[2]));
    }
    std::size_t rejected = 0;
    std::string errors;
    {
        OmerrCapture capture;
        for (lot::Triangle t : mesh.triangles()) {
            if (t[0] >= n_points || t[1] >= n_points || t[2] >= n_points) {
                ++rejected;
                continue;
            }
            if (!om.add_face(vh[t[0]], vh[t[1]], vh[t[2]]).is_valid()) ++rejected;
        }
        errors = capture.text();
    }
    std::size_t non_manifold = 0;
    for (auto v : om.vertices())
        if (!om.is_manifold(v)) ++non_manifold;
    const std::size_t loops = boundary_loops(om), comps = components(om);

    // what became of each point agrees with the faces
    auto status = mesh.point_status();
    std::vector<bool> referenced(n_points, false);
    for (lot::Triangle t : mesh.triangles())
        for (auto i : t)
            if (i < n_points) referenced[i] = true;
    std::size_t status_mismatch = 0, duplicates = 0, unused = 0;
    for (std::size_t i = 0; i < n_points; ++i) {
        const bool used = status.first[i] == LOT_POINT_STATUS_USED;
        duplicates += status.first[i] == LOT_POINT_STATUS_DUPLICATE;
        unused += status.first[i] == LOT_POINT_STATUS_UNUSED;
        if (used != referenced[i]) ++status_mismatch;
    }

    std::printf("%-40s points %8zu  triangles %8zu  rejected %zu  non-manifold %zu  loops %zu/%zu  "
                "components %zu/%zu  duplicates %zu  unused %zu  %.2fs\n",
                name.c_str(), n_points, mesh.triangle_count(), rejected, non_manifold, loops,
                s.boundary_loops, comps, s.components, duplicates, unused, s.seconds);
    check(mesh.triangle_count() > 0, tag + "the mesh has triangles");
    check(rejected == 0, tag + std::to_string(rejected) + " faces rejected by OpenMesh add_face: " + errors);
    check(errors.empty(), tag + "OpenMesh reported: " + errors);
    check(non_manifold == 0, tag + std::to_string(non_manifold) + " non-manifold vertices");
    check(loops == s.boundary_loops, tag + "boundary loops: OpenMesh " + std::to_string(loops) +
                                         ", lot " + std::to_string(s.boundary_loops));
    check(comps == s.components, tag + "components: OpenMesh " + std::to_string(comps) + ", lot " +
                                     std::to_string(s.components));
    check(s.triangles == mesh.triangle_count() && s.points == n_points, tag + "summary counts");
    check(status_mismatch == 0, tag + std::to_string(status_mismatch) + " points whose status disagrees with the faces");
    check(duplicates == s.merged_duplicates, tag + "duplicate statuses == merged_duplicates");

    // write with OpenMesh::IO and read back
    const auto dir = std::filesystem::temp_directory_path() /
                     ("lot_harness_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    for (const char *ext : {".om", ".off"}) {
        const std::string file = (dir / (name + ext)).string();
        check(OpenMesh::IO::write_mesh(om, file), tag + "write " + file);
        TriMesh back;
        OmerrCapture capture;
        const bool read = OpenMesh::IO::read_mesh(back, file);
        check(read && back.n_faces() == om.n_faces(),
              tag + "read back " + file + ": " + std::to_string(back.n_faces()) + " faces of " +
                  std::to_string(om.n_faces()) + " " + capture.text());
    }
    std::filesystem::remove_all(dir);
    return rejected;
}

std::size_t judge_points(const Points &p, const lot::Mesh &mesh) {
    return judge(p.name, mesh, p.size(), [&](std::size_t i, float out[3]) {
        out[0] = p.xyz[3 * i];
        out[1] = p.xyz[3 * i + 1];
        out[2] = p.xyz[3 * i + 2];
    });
}

int run_cloud(const std::string &path) {
    const ply::Cloud cloud = ply::read(path);
    const std::string name = std::filesystem::path(path).stem().string();
    const auto t0 = Clock::now();
    lot::Mesh mesh = lot::triangulate_strided(cloud.xyz(), cloud.n_points, cloud.stride);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("%s: triangulated in %.2fs (stride %zu)\n", name.c_str(), seconds, cloud.stride);
    const std::size_t rejected = judge(name, mesh, cloud.n_points, [&](std::size_t i, float out[3]) { cloud.point(i, out); });
    std::printf("openmesh: %s: %zu faces rejected\n", name.c_str(), rejected);
    return 0;
}

int run_generated() {
    for (const Points &p : generated_clouds()) {
        lot::Mesh mesh = lot::triangulate(p.xyz.data(), p.size());
        judge_points(p, mesh);
        const lot_summary s = mesh.summary();
        if (p.name == "grid_10x10") {
            check(mesh.triangle_count() == 162, "[grid_10x10] 162 triangles, got " + std::to_string(mesh.triangle_count()));
            check(s.boundary_loops == 1 && s.components == 1, "[grid_10x10] one loop, one component");
        }
        if (p.name.rfind("doubled_", 0) == 0) {
            check(s.merged_duplicates == p.size() / 2, "[" + p.name + "] every second copy merged");
        }
        // the same cloud as doubles far from the origin, and as an interleaved buffer
        std::vector<double> far(p.xyz.size());
        std::vector<float> interleaved(2 * p.xyz.size());
        for (std::size_t i = 0; i < p.xyz.size(); ++i) {
            far[i] = 1.0e6 + static_cast<double>(p.xyz[i]);
        }
        for (std::size_t i = 0; i < p.size(); ++i)  // x y z, then 3 padding floats
            for (int k = 0; k < 3; ++k) {
                interleaved[6 * i + k] = p.xyz[3 * i + k];
                interleaved[6 * i + 3 + k] = -7.0f;
            }
        lot::Mesh strided = lot::triangulate_strided(interleaved.data(), p.size(), 6 * sizeof(float));
        check(strided.copy_indices() == mesh.copy_indices(), "[" + p.name + "] strided == packed");
        lot::Mesh offset = lot::triangulate(far.data(), p.size());
        if (p.name.rfind("grid_", 0) == 0) {  // exactly representable: identical after centring
            check(offset.copy_indices() == mesh.copy_indices(), "[" + p.name + "] f64 at 1e6 == f32 at 0");
        } else {
            check(offset.triangle_count() > 0, "[" + p.name + "] f64 at 1e6 triangulates");
        }
    }
    return 0;
}

int run_cancel() {
    Points p = fibonacci_sphere(60000);
    // the stages this cloud goes through, in order
    std::vector<std::string> stages;
    lot::Mesh full = lot::triangulate(p.xyz.data(), p.size(), lot::Params(), [&](float, const char *stage) {
        if (stages.empty() || stages.back() != stage) stages.push_back(stage);
        return true;
    });
    check(stages.size() >= 2, "at least two stages report progress");
    for (const std::string &target : stages) {
        double worst_ms = 0;
        bool ok_latency = false;
        for (int attempt = 0; attempt < 3 && !ok_latency; ++attempt) {
            Clock::time_point cancelled_at{};
            int calls_after = 0;
            lot_mesh *out = reinterpret_cast<lot_mesh *>(&passed);  // sentinel, never a mesh
            lot::Params params;
            auto on_progress = [](void *userdata, float, const char *stage) -> int {
                auto *state = static_cast<std::pair<const std::string *, std::pair<Clock::time_point *, int *>> *>(userdata);
                if (*state->second.first != Clock::time_point{}) {
                    ++*state->second.second;
                    return 1;
                }
                if (*state->first == stage) {
                    *state->second.first = Clock::now();
                    return 1;
                }
                return 0;
            };
            std::pair<const std::string *, std::pair<Clock::time_point *, int *>> state{&target, {&cancelled_at, &calls_after}};
            const lot_status status = lot_triangulate(p.xyz.data(), p.size(), &params.raw(), on_progress, &state, &out);
            const double ms = std::chrono::duration<double, std::milli>(Clock::now() - cancelled_at).count();
            worst_ms = std::max(worst_ms, ms);
            check(status == LOT_STATUS_CANCELLED, "cancel at " + target + ": status " + lot_status_message(status));
            check(out == reinterpret_cast<lot_mesh *>(&passed), "cancel at " + target + ": *out untouched");
            check(calls_after == 0, "cancel at " + target + ": no callback after cancelling");
            check(lot::last_error_detail().find("cancel") != std::string::npos, "cancel detail");
            ok_latency = ms <= 50.0;
            std::printf("cancel at %-12s returned %.1f ms after the callback said stop\n", target.c_str(), ms);
        }
        check(ok_latency, "cancel at " + target + " returns within 50 ms (best of 3 tries; worst " + std::to_string(worst_ms) + " ms)");
    }
    // through the C++ wrapper: an exception thrown by the callback cancels and comes back out
    bool threw = false;
    try {
        lot::triangulate(p.xyz.data(), p.size(), lot::Params(), [](float, const char *) -> bool { throw std::runtime_error("stop"); });
    } catch (const std::runtime_error &e) {
        threw = std::string(e.what()) == "stop";
    }
    check(threw, "an exception from the progress callback is rethrown");
    try {
        lot::triangulate(p.xyz.data(), p.size(), lot::Params(), [](float, const char *) { return false; });
        check(false, "returning false cancels");
    } catch (const lot::Error &e) {
        check(e.status() == LOT_STATUS_CANCELLED, "returning false gives LOT_STATUS_CANCELLED");
    }
    return 0;
}

int run_progress() {
    const std::set<std::string> known = {"validate", "grid", "neighbours", "duplicates", "denoise", "growth", "holes", "finish"};
    Points p = noisy_patch(250000, 3);
    double best_gap = std::numeric_limits<double>::infinity();
    for (int attempt = 0; attempt < 3 && best_gap > 100.0; ++attempt) {
        struct Call {
            Clock::time_point at;
            float fraction;
            std::string stage;
        };
        std::vector<Call> calls;
        std::set<std::string> unknown;
        bool bad_fraction = false;
        const std::thread::id caller = std::this_thread::get_id();
        bool other_thread = false;
        const auto t0 = Clock::now();
        lot::Mesh mesh = lot::triangulate(p.xyz.data(), p.size(), lot::Params(), [&](float fraction, const char *stage) {
            calls.push_back({Clock::now(), fraction, stage});
            if (!known.count(stage)) unknown.insert(stage);
            if (!(fraction >= 0.0f && fraction <= 1.0f)) bad_fraction = true;
            if (std::this_thread::get_id() != caller) other_thread = true;
            return true;
        });
        const auto t1 = Clock::now();
        double gap = 0;
        std::string where = "start";
        Clock::time_point last = t0;
        std::string last_label = "start";
        for (auto &c : calls) {
            const double ms = std::chrono::duration<double, std::milli>(c.at - last).count();
            const std::string label = c.stage + " " + std::to_string(c.fraction);
            if (ms > gap) {
                gap = ms;
                where = "between " + last_label + " and " + label;
            }
            last = c.at;
            last_label = label;
        }
        const double tail = std::chrono::duration<double, std::milli>(t1 - last).count();
        if (tail > gap) {
            gap = tail;
            where = "between " + last_label + " and the return";
        }
        best_gap = std::min(best_gap, gap);
        std::printf("progress: %zu calls over %.0f ms, longest gap %.1f ms (%s)\n", calls.size(),
                    std::chrono::duration<double, std::milli>(t1 - t0).count(), gap, where.c_str());
        check(!calls.empty(), "the callback is called");
        check(unknown.empty(), "stage names are the documented ones");
        check(!bad_fraction, "fractions are in [0, 1]");
        check(!other_thread, "the callback runs on the calling thread");
    }
    check(best_gap <= 100.0, "a callback at least every 100 ms (best of 3 runs: " + std::to_string(best_gap) + " ms)");
    return 0;
}

/// Expects `status` with `needle` in the detail, and *out untouched.
void expect_failure(const std::string &what, lot_status status, lot_status expected, const std::string &needle,
                    lot_mesh *&out, lot_mesh *sentinel) {
    const std::string detail = lot::last_error_detail();
    std::printf("%-28s -> %-30s %s\n", what.c_str(), lot_status_message(status), detail.c_str());
    check(status == expected, what + ": expected " + lot_status_message(expected) + ", got " + lot_status_message(status));
    check(detail.find(needle) != std::string::npos, what + ": detail \"" + detail + "\" lacks \"" + needle + "\"");
    check(status == LOT_STATUS_OK || out == sentinel, what + ": *out untouched");
    if (status == LOT_STATUS_OK) {  // an unexpected success: keep the later checks independent
        lot_mesh_free(out);
        out = sentinel;
    }
}

int run_errors() {
    lot_mesh *const sentinel = reinterpret_cast<lot_mesh *>(&failed);
    lot_mesh *out = sentinel;
    Points g = grid(10, 10);
    lot_params params;

    expect_failure("NULL xyz", lot_triangulate(nullptr, 100, nullptr, nullptr, nullptr, &out), LOT_STATUS_NULL_ARGUMENT, "xyz", out, sentinel);
    expect_failure("NULL out", lot_triangulate(g.xyz.data(), 100, nullptr, nullptr, nullptr, nullptr), LOT_STATUS_NULL_ARGUMENT, "out", out, sentinel);
    Points nan = g;
    nan.xyz[3 * 17 + 2] = std::numeric_limits<float>::quiet_NaN();
    expect_failure("NaN at point 17", lot_triangulate(nan.xyz.data(), 100, nullptr, nullptr, nullptr, &out), LOT_STATUS_NON_FINITE, "point 17", out, sentinel);
    Points inf = g;
    inf.xyz[3 * 42] = std::numeric_limits<float>::infinity();
    expect_failure("inf at point 42", lot_triangulate(inf.xyz.data(), 100, nullptr, nullptr, nullptr, &out), LOT_STATUS_NON_FINITE, "point 42", out, sentinel);
    std::vector<double> nan_d(300, 1.0);
    nan_d[3 * 5 + 1] = std::nan("");
    expect_failure("NaN double at point 5", lot_triangulate_f64(nan_d.data(), 100, nullptr, nullptr, nullptr, &out), LOT_STATUS_NON_FINITE, "point 5", out, sentinel);
    expect_failure("2 points", lot_triangulate(g.xyz.data(), 2, nullptr, nullptr, nullptr, &out), LOT_STATUS_TOO_FEW_POINTS, "too few", out, sentinel);
    expect_failure("0 points", lot_triangulate(nullptr, 0, nullptr, nullptr, nullptr, &out), LOT_STATUS_TOO_FEW_POINTS, "too few", out, sentinel);
    std::vector<float> same(30, 1.5f);
    expect_failure("10 equal points", lot_triangulate(same.data(), 10, nullptr, nullptr, nullptr, &out), LOT_STATUS_TOO_FEW_POINTS, "distinct", out, sentinel);
    Points line;
    for (int i = 0; i < 50; ++i) line.add(i, 2.0 * i, -i);
    expect_failure("50 collinear points", lot_triangulate(line.xyz.data(), 50, nullptr, nullptr, nullptr, &out), LOT_STATUS_COLLINEAR, "collinear", out, sentinel);
    lot_params_init(&params);
    params.k = 2;
    expect_failure("k = 2", lot_triangulate(g.xyz.data(), 100, &params, nullptr, nullptr, &out), LOT_STATUS_INVALID_PARAMETER, "`k`", out, sentinel);
    lot_params_init(&params);
    params.max_normal_angle_deg = std::numeric_limits<float>::quiet_NaN();
    expect_failure("NaN angle", lot_triangulate(g.xyz.data(), 100, &params, nullptr, nullptr, &out), LOT_STATUS_INVALID_PARAMETER, "max_normal_angle_deg", out, sentinel);
    lot_params_init(&params);
    params.struct_size = 7;
    expect_failure("struct_size 7", lot_triangulate(g.xyz.data(), 100, &params, nullptr, nullptr, &out), LOT_STATUS_INVALID_PARAMETER, "struct_size", out, sentinel);
    lot_params_init(&params);
    params.max_points = 99;
    expect_failure("max_points 99", lot_triangulate(g.xyz.data(), 100, &params, nullptr, nullptr, &out), LOT_STATUS_TOO_MANY_POINTS, "99", out, sentinel);
    expect_failure("stride 8", lot_triangulate_strided(g.xyz.data(), 100, 8, nullptr, nullptr, nullptr, &out), LOT_STATUS_INVALID_PARAMETER, "stride", out, sentinel);

    // the C++ wrapper turns the same failures into lot::Error
    try {
        lot::triangulate(nan.xyz.data(), 100);
        check(false, "lot::triangulate throws on NaN");
    } catch (const lot::Error &e) {
        check(e.status() == LOT_STATUS_NON_FINITE && e.detail().find("point 17") != std::string::npos, "lot::Error carries status and detail");
        check(std::string(e.what()).find("point 17") != std::string::npos, "lot::Error::what has the detail");
    }
    // details are per thread
    std::string other;
    std::thread([&] { other = lot::last_error_detail(); }).join();
    check(other.empty(), "another thread sees no detail");
    check(std::string(lot_status_message(12345)) == "unknown status", "unknown status message");
    check(lot::version() == LOT_VERSION_STRING, "library version == header version");
    return 0;
}

struct Outcome {
    std::vector<std::uint32_t> indices;
    lot_summary summary{};
    std::string error;
};

Outcome triangulate_once(const Points &p) {
    Outcome o;
    try {
        lot::Mesh m = lot::triangulate(p.xyz.data(), p.size());
        o.indices = m.copy_indices();
        o.summary = m.summary();
        o.summary.seconds = 0;
    } catch (const std::exception &e) {
        o.error = e.what();
    }
    return o;
}

int run_threads(const std::vector<std::string> &files) {
    std::vector<Points> clouds = generated_clouds();
    clouds.push_back(fibonacci_sphere(5000));
    for (const std::string &f : files) {
        ply::Cloud c = ply::read(f);
        Points p{std::filesystem::path(f).stem().string(), {}};
        for (std::size_t i = 0; i < c.n_points; ++i) {
            float q[3];
            c.point(i, q);
            p.add(q[0], q[1], q[2]);
        }
        clouds.push_back(std::move(p));
    }
    clouds.resize(std::min<std::size_t>(clouds.size(), 8));
    while (clouds.size() < 8) clouds.push_back(fibonacci_sphere(1000 + 300 * static_cast<int>(clouds.size())));
    std::vector<Outcome> serial, parallel(clouds.size());
    for (const Points &p : clouds) serial.push_back(triangulate_once(p));
    for (int round = 0; round < 2; ++round) {
        std::vector<std::thread> threads;
        std::atomic<int> ready{0};
        for (std::size_t i = 0; i < clouds.size(); ++i)
            threads.emplace_back([&, i] {
                ++ready;
                while (ready.load() < static_cast<int>(clouds.size())) std::this_thread::yield();
                parallel[i] = triangulate_once(clouds[i]);
            });
        for (auto &t : threads) t.join();
        for (std::size_t i = 0; i < clouds.size(); ++i) {
            const std::string tag = "[" + clouds[i].name + " round " + std::to_string(round) + "] ";
            check(serial[i].error.empty() && parallel[i].error.empty(), tag + "no error: " + serial[i].error + parallel[i].error);
            check(parallel[i].indices == serial[i].indices, tag + "8 threads at once == serial: triangles");
            check(std::memcmp(&parallel[i].summary, &serial[i].summary, sizeof(lot_summary)) == 0, tag + "summary");
        }
    }
    std::printf("threads: %zu clouds triangulated concurrently, twice\n", clouds.size());
    return 0;
}

}  // namespace

int main(int argc, char **argv) {
    const std::string mode = argc > 1 ? argv[1] : "";
    try {
        if (mode == "cloud" && argc == 3) {
            run_cloud(argv[2]);
        } else if (mode == "generated") {
            run_generated();
        } else if (mode == "cancel") {
            run_cancel();
        } else if (mode == "progress") {
            run_progress();
        } else if (mode == "errors") {
            run_errors();
        } else if (mode == "threads") {
            run_threads(std::vector<std::string>(argv + 2, argv + argc));
        } else {
            std::cerr << "usage: lot_harness cloud FILE.ply | generated | cancel | progress | errors | threads [FILE.ply...]\n";
            return 2;
        }
    } catch (const std::exception &e) {
        check(false, std::string("exception: ") + e.what());
    }
    std::printf("%s: %d passed, %d failed\n", mode.c_str(), passed, failed);
    return failed == 0 ? 0 : 1;
}
