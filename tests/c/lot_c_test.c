/* A plain C99 program over lot.h: triangulates generated clouds through every entry point and
 * checks the error paths. Built with -std=c99 -Wall -Wextra -Werror -pedantic by ctest (also
 * under valgrind memcheck) and by `cargo test` (tests/ffi_c_program.rs). Exits 0 when every
 * check passes and prints "N passed, M failed". */

#include "lot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int passed = 0;
static int failed = 0;

#define CHECK(cond)                                                           \
    do {                                                                      \
        if (cond) {                                                           \
            passed++;                                                         \
        } else {                                                              \
            failed++;                                                         \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
        }                                                                     \
    } while (0)

/* The detail of the last failure on this thread, in a static buffer. */
static const char *detail(void) {
    static char buffer[512];
    size_t n = lot_last_error_detail(buffer, sizeof buffer);
    CHECK(n == strlen(buffer) || n >= sizeof buffer);
    return buffer;
}

/* A w x h grid of unit spacing in the plane z = 0, row-major along x. */
static float *grid(size_t w, size_t h) {
    float *xyz = malloc(3 * w * h * sizeof *xyz);
    size_t i;
    if (!xyz) {
        abort();
    }
    for (i = 0; i < w * h; i++) {
        xyz[3 * i] = (float)(i % w);
        xyz[3 * i + 1] = (float)(i / w);
        xyz[3 * i + 2] = 0.0f;
    }
    return xyz;
}

struct progress_log {
    int calls;
    int cancel_at; /* cancel on this call (1-based); 0: never */
    int bad_fraction;
    int null_stage;
};

static int on_progress(void *userdata, float fraction, const char *stage) {
    struct progress_log *log = userdata;
    log->calls++;
    if (!(fraction >= 0.0f && fraction <= 1.0f)) {
        log->bad_fraction++;
    }
    if (stage == NULL || stage[0] == '\0') {
        log->null_stage++;
    }
    return log->cancel_at != 0 && log->calls >= log->cancel_at;
}

/* Checks the invariants of a mesh made from n points. */
static void check_mesh(const lot_mesh *mesh, size_t n) {
    size_t count = lot_mesh_triangle_count(mesh);
    const uint32_t *tri = lot_mesh_triangles(mesh);
    uint32_t *copy = malloc((3 * count + 1) * sizeof *copy);
    uint32_t *status = malloc(n * sizeof *status);
    uint32_t *rep = malloc(n * sizeof *rep);
    lot_summary summary;
    size_t i;
    if (!copy || !status || !rep) {
        abort();
    }
    CHECK(lot_mesh_point_count(mesh) == n);
    CHECK(count > 0 && tri != NULL);
    CHECK(lot_mesh_copy_triangles(mesh, copy, 3 * count) == LOT_STATUS_OK);
    CHECK(count == 0 || memcmp(copy, tri, 3 * count * sizeof *copy) == 0);
    if (count > 0) {
        CHECK(lot_mesh_copy_triangles(mesh, copy, 3 * count - 1) == LOT_STATUS_BUFFER_TOO_SMALL);
    }
    for (i = 0; i < 3 * count; i++) {
        if (tri[i] >= n) {
            CHECK(tri[i] < n);
            break;
        }
    }
    CHECK(lot_mesh_copy_point_status(mesh, status, rep, n) == LOT_STATUS_OK);
    CHECK(lot_mesh_copy_point_status(mesh, status, NULL, n) == LOT_STATUS_OK);
    CHECK(n == 0 || lot_mesh_copy_point_status(mesh, status, rep, n - 1) == LOT_STATUS_BUFFER_TOO_SMALL);
    for (i = 0; i < n; i++) {
        int ok = status[i] <= LOT_POINT_STATUS_UNUSED && rep[i] < n &&
                 (status[i] == LOT_POINT_STATUS_DUPLICATE || rep[i] == i);
        if (!ok) {
            CHECK(ok); /* point status or representative out of range */
            break;
        }
    }
    CHECK(lot_mesh_summary(mesh, &summary) == LOT_STATUS_OK);
    CHECK(summary.struct_size == sizeof summary);
    CHECK(summary.points == n);
    CHECK(summary.triangles == count);
    CHECK(summary.seconds >= 0.0);
    free(copy);
    free(status);
    free(rep);
}

static void test_version(void) {
    CHECK(strcmp(lot_version_string(), LOT_VERSION_STRING) == 0);
    CHECK(LOT_VERSION_NUMBER == LOT_VERSION_MAJOR * 10000 + LOT_VERSION_MINOR * 100 + LOT_VERSION_PATCH);
}

static void test_status_messages(void) {
    uint32_t s;
    for (s = LOT_STATUS_OK; s <= LOT_STATUS_BUFFER_TOO_SMALL; s++) {
        const char *m = lot_status_message(s);
        CHECK(m != NULL && m[0] != '\0' && strcmp(m, "unknown status") != 0);
    }
    CHECK(strcmp(lot_status_message(4000000000u), "unknown status") == 0);
}

static void test_grid(void) {
    float *xyz = grid(10, 10);
    lot_params params;
    struct progress_log log = {0, 0, 0, 0};
    lot_mesh *mesh = NULL;
    lot_summary summary;
    CHECK(lot_params_init(&params) == LOT_STATUS_OK);
    CHECK(params.struct_size == sizeof params);
    CHECK(params.k == 24);
    params.threads = 2;
    CHECK(lot_triangulate(xyz, 100, &params, on_progress, &log, &mesh) == LOT_STATUS_OK);
    CHECK(mesh != NULL);
    if (mesh) {
        check_mesh(mesh, 100);
        CHECK(lot_mesh_triangle_count(mesh) == 162); /* 2 * 9 * 9 */
        CHECK(lot_mesh_summary(mesh, &summary) == LOT_STATUS_OK);
        CHECK(summary.boundary_loops == 1);
        CHECK(summary.components == 1);
        CHECK(summary.unused_points == 0);
    }
    CHECK(log.calls > 0);
    CHECK(log.bad_fraction == 0 && log.null_stage == 0);
    lot_mesh_free(mesh);
    free(xyz);
}

/* The same grid through the double, strided float and strided double entry points gives the
 * same triangles; the double grid is moved far from the origin, where float would lose it. */
static void test_layouts(void) {
    struct vertex {
        float normal[3];
        float pos[3];
        unsigned char rgba[4];
    };
    const size_t n = 64;
    float *xyz = grid(8, 8);
    double *xyz_d = malloc(3 * n * sizeof *xyz_d);
    double *xyzw_d = malloc(4 * n * sizeof *xyzw_d);
    struct vertex *v = malloc(n * sizeof *v);
    lot_mesh *a = NULL, *b = NULL, *c = NULL, *d = NULL;
    size_t i, count;
    if (!xyz_d || !xyzw_d || !v) {
        abort();
    }
    for (i = 0; i < n; i++) {
        int axis;
        for (axis = 0; axis < 3; axis++) {
            double offset = axis == 2 ? 0.0 : 5.0e6;
            xyz_d[3 * i + axis] = offset + xyz[3 * i + axis];
            xyzw_d[4 * i + axis] = xyz[3 * i + axis];
            v[i].pos[axis] = xyz[3 * i + axis];
            v[i].normal[axis] = axis == 2 ? 1.0f : 0.0f;
        }
        xyzw_d[4 * i + 3] = 1.0;
        memset(v[i].rgba, 255, sizeof v[i].rgba);
    }
    CHECK(lot_triangulate(xyz, n, NULL, NULL, NULL, &a) == LOT_STATUS_OK);
    CHECK(lot_triangulate_f64(xyz_d, n, NULL, NULL, NULL, &b) == LOT_STATUS_OK);
    CHECK(lot_triangulate_strided(v[0].pos, n, sizeof *v, NULL, NULL, NULL, &c) == LOT_STATUS_OK);
    CHECK(lot_triangulate_strided_f64(xyzw_d, n, 4 * sizeof *xyzw_d, NULL, NULL, NULL, &d) == LOT_STATUS_OK);
    if (a && b && c && d) {
        count = lot_mesh_triangle_count(a);
        check_mesh(a, n);
        CHECK(count == 2 * 7 * 7);
        CHECK(lot_mesh_triangle_count(b) == count && lot_mesh_triangle_count(c) == count &&
              lot_mesh_triangle_count(d) == count);
        if (lot_mesh_triangle_count(b) == count && lot_mesh_triangle_count(c) == count &&
            lot_mesh_triangle_count(d) == count && count > 0) {
            size_t bytes = 3 * count * sizeof(uint32_t);
            CHECK(memcmp(lot_mesh_triangles(a), lot_mesh_triangles(b), bytes) == 0);
            CHECK(memcmp(lot_mesh_triangles(a), lot_mesh_triangles(c), bytes) == 0);
            CHECK(memcmp(lot_mesh_triangles(a), lot_mesh_triangles(d), bytes) == 0);
        }
    }
    lot_mesh_free(a);
    lot_mesh_free(b);
    lot_mesh_free(c);
    lot_mesh_free(d);
    free(xyz);
    free(xyz_d);
    free(xyzw_d);
    free(v);
}

static void test_errors(void) {
    float *xyz = grid(10, 10);
    lot_mesh *const sentinel = (lot_mesh *)&passed; /* never a real mesh */
    lot_mesh *out = sentinel;
    lot_params params;
    float two[6] = {0, 0, 0, 1, 0, 0};

    CHECK(lot_triangulate(NULL, 100, NULL, NULL, NULL, &out) == LOT_STATUS_NULL_ARGUMENT);
    CHECK(strstr(detail(), "xyz") != NULL);
    CHECK(lot_triangulate(xyz, 100, NULL, NULL, NULL, NULL) == LOT_STATUS_NULL_ARGUMENT);
    CHECK(strstr(detail(), "out") != NULL);

    xyz[3 * 17 + 1] = (float)NAN;
    CHECK(lot_triangulate(xyz, 100, NULL, NULL, NULL, &out) == LOT_STATUS_NON_FINITE);
    CHECK(strstr(detail(), "point 17") != NULL);
    xyz[3 * 17 + 1] = 1.0f;

    CHECK(lot_triangulate(two, 2, NULL, NULL, NULL, &out) == LOT_STATUS_TOO_FEW_POINTS);
    CHECK(strstr(detail(), "too few") != NULL);
    CHECK(lot_triangulate(NULL, 0, NULL, NULL, NULL, &out) == LOT_STATUS_TOO_FEW_POINTS);

    CHECK(lot_params_init(&params) == LOT_STATUS_OK);
    params.k = 2;
    CHECK(lot_triangulate(xyz, 100, &params, NULL, NULL, &out) == LOT_STATUS_INVALID_PARAMETER);
    CHECK(strstr(detail(), "`k`") != NULL);
    CHECK(lot_params_init(&params) == LOT_STATUS_OK);
    params.struct_size = 3;
    CHECK(lot_triangulate(xyz, 100, &params, NULL, NULL, &out) == LOT_STATUS_INVALID_PARAMETER);
    CHECK(strstr(detail(), "struct_size") != NULL);
    CHECK(lot_params_init(&params) == LOT_STATUS_OK);
    params.max_points = 10;
    CHECK(lot_triangulate(xyz, 100, &params, NULL, NULL, &out) == LOT_STATUS_TOO_MANY_POINTS);
    CHECK(lot_triangulate_strided(xyz, 100, 8, NULL, NULL, NULL, &out) == LOT_STATUS_INVALID_PARAMETER);
    CHECK(strstr(detail(), "stride") != NULL);

    CHECK(lot_params_init(NULL) == LOT_STATUS_NULL_ARGUMENT);
    CHECK(lot_mesh_summary(NULL, NULL) == LOT_STATUS_NULL_ARGUMENT);
    CHECK(lot_mesh_copy_triangles(NULL, NULL, 0) == LOT_STATUS_NULL_ARGUMENT);
    CHECK(lot_mesh_triangle_count(NULL) == 0 && lot_mesh_point_count(NULL) == 0);
    CHECK(lot_mesh_triangles(NULL) == NULL);
    lot_mesh_free(NULL);

    CHECK(out == sentinel); /* never written on failure */
    free(xyz);
}

static void test_cancel(void) {
    float *xyz = grid(40, 40);
    lot_mesh *const sentinel = (lot_mesh *)&failed;
    lot_mesh *out = sentinel;
    struct progress_log log = {0, 1, 0, 0};
    CHECK(lot_triangulate(xyz, 1600, NULL, on_progress, &log, &out) == LOT_STATUS_CANCELLED);
    CHECK(log.calls == 1); /* not called again after cancelling */
    CHECK(out == sentinel);
    log.calls = 0;
    log.cancel_at = 3;
    CHECK(lot_triangulate(xyz, 1600, NULL, on_progress, &log, &out) == LOT_STATUS_CANCELLED);
    CHECK(out == sentinel);
    CHECK(strstr(detail(), "cancel") != NULL);
    free(xyz);
}

int main(void) {
    test_version();
    test_status_messages();
    test_grid();
    test_layouts();
    test_errors();
    test_cancel();
    printf("lot C ABI %s\n", lot_version_string());
    printf("c-abi: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
