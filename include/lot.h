/*
 * lot.h: the C ABI of lot, local optimum triangulation.
 *
 * An unorganized 3D point cloud in (packed or strided float/double x y z), a manifold,
 * consistently oriented triangle mesh out, whose vertices are the input points.
 *
 * Threading: every function may be called from any thread, and concurrent calls on
 * different inputs are safe. A lot_mesh is immutable and may be read from several threads at
 * once, but not while it is being freed. The detail of a failure (lot_last_error_detail) is
 * kept per thread.
 *
 * Errors: fallible functions return a lot_status; out-parameters are written only on
 * success. No Rust panic ever crosses into the caller: it becomes LOT_STATUS_INTERNAL_ERROR.
 *
 * Licence: MIT OR Apache-2.0.
 */

#ifndef LOT_H
#define LOT_H

/* Generated with cbindgen:0.29.4 */

/* Generated from src/ffi/ by cbindgen (cbindgen.toml). Do not edit: regenerate with
 * `LOT_BLESS=1 cargo test --test header_fresh`. */

#include <stddef.h>
#include <stdint.h>

/** Major version of this header (from the crate version). */
#define LOT_VERSION_MAJOR 0
/** Minor version of this header. */
#define LOT_VERSION_MINOR 1
/** Patch version of this header. */
#define LOT_VERSION_PATCH 0
/** The version of this header as a string; compare with lot_version_string(). */
#define LOT_VERSION_STRING "0.1.0"
/** The version as one comparable number: MAJOR * 10000 + MINOR * 100 + PATCH. */
#define LOT_VERSION_NUMBER 100


/**
 * The result of a fallible `lot_` function. The numeric values are part of the ABI: they never
 * change and are never reused; new codes are appended.
 */
enum lot_status
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : uint32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
    /**
     * Success; out-parameters were written.
     */
    LOT_STATUS_OK = 0,
    /**
     * A pointer argument that must not be NULL was NULL. The detail names it.
     */
    LOT_STATUS_NULL_ARGUMENT = 1,
    /**
     * A `lot_params` field or another argument is out of range. The detail names it and says
     * why.
     */
    LOT_STATUS_INVALID_PARAMETER = 2,
    /**
     * A point has a NaN or infinite coordinate. The detail gives its index and axis.
     */
    LOT_STATUS_NON_FINITE = 3,
    /**
     * Fewer than 3 distinct points (after merging duplicates): no triangle can be made.
     */
    LOT_STATUS_TOO_FEW_POINTS = 4,
    /**
     * More points than `lot_params.max_points` allows (or than the library can address).
     */
    LOT_STATUS_TOO_MANY_POINTS = 5,
    /**
     * All distinct points lie on one line: they span no surface.
     */
    LOT_STATUS_COLLINEAR = 6,
    /**
     * The progress callback returned non-zero; nothing was written to the out-parameter.
     */
    LOT_STATUS_CANCELLED = 7,
    /**
     * An allocation failed.
     */
    LOT_STATUS_OUT_OF_MEMORY = 8,
    /**
     * A bug in lot (a broken invariant or a caught panic). The detail says where; please
     * report it. The library stays usable.
     */
    LOT_STATUS_INTERNAL_ERROR = 9,
    /**
     * A caller buffer is smaller than the data to copy into it; nothing was written.
     */
    LOT_STATUS_BUFFER_TOO_SMALL = 10,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum lot_status lot_status;
#else
typedef uint32_t lot_status;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

/**
 * What became of one input point (`lot_mesh_copy_point_status`). Stable numeric values.
 */
enum lot_point_status
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : uint32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
    /**
     * A vertex of at least one triangle.
     */
    LOT_POINT_STATUS_USED = 0,
    /**
     * Merged into another, (nearly) coincident point, which carries the mesh.
     */
    LOT_POINT_STATUS_DUPLICATE = 1,
    /**
     * Not part of the mesh: isolated, or where no valid triangle reaches.
     */
    LOT_POINT_STATUS_UNUSED = 2,
    /**
     * Left out by the denoising step (`lot_params.denoise`): off the local surface, or isolated.
     */
    LOT_POINT_STATUS_OUTLIER = 3,
    /**
     * Left out by the denoising step as redundant: the representative, a point within the noise
     * of the overlapping scans, was kept instead.
     */
    LOT_POINT_STATUS_THINNED = 4,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum lot_point_status lot_point_status;
#else
typedef uint32_t lot_point_status;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

/**
 * A finished triangulation: triangles indexing the caller's points, what became of each point,
 * and summary counts. Created by `lot_triangulate*`, released with `lot_mesh_free`. Immutable:
 * it may be read from several threads at once.
 */
typedef struct lot_mesh lot_mesh;

/**
 * Triangulation parameters. Fill with `lot_params_init` (which sets `struct_size` and every
 * default), then override fields. Passing NULL instead of a `lot_params` means all defaults.
 * See the Rust documentation of `lot::Params` for the meaning and range of each field.
 */
typedef struct lot_params {
    /**
     * `sizeof(lot_params)` as the caller was compiled; set by `lot_params_init`. It lets the
     * struct grow without breaking callers built against an older header.
     */
    size_t struct_size;
    /**
     * Neighbours per point (the paper's K). Range 4..=128; default 24.
     */
    uint32_t k;
    /**
     * Largest angle, in degrees, between the normals of a new triangle and the triangle across
     * the expanded edge. Range (0, 180); default 60.
     */
    float max_normal_angle_deg;
    /**
     * Lower bound of a candidate's distance to the edge, as a multiple of the edge length.
     * Default 1/3.
     */
    float min_edge_distance_ratio;
    /**
     * Upper bound of a candidate's distance to the edge, as a multiple of the edge length, in
     * the first pass and for seeds (the relaxed pass doubles it, and beyond that takes only
     * moves along rows of points, within the k-nearest radius). Default 3.
     */
    float max_edge_distance_ratio;
    /**
     * Points closer than this fraction of their local spacing are merged as duplicates.
     * Range [0, 0.1]; default 1e-4.
     */
    float duplicate_tolerance;
    /**
     * Boundary loops of at most this many edges are closed. Range 3..=1000; default 24.
     */
    uint32_t max_hole_edges;
    /**
     * Non-zero: seed again from an unused point when a front is exhausted (default 1).
     */
    uint32_t reseed;
    /**
     * Worker threads; 0 means all cores (default). The mesh does not depend on it.
     */
    uint32_t threads;
    /**
     * Refuse clouds with more points than this; 0 means no limit (default).
     */
    size_t max_points;
    /**
     * Non-zero: leave outliers out and thin overlapping raw scans to one layer before meshing
     * (default 0). Points are chosen, never moved.
     */
    uint32_t denoise;
} lot_params;

/**
 * Counts describing a finished triangulation (`lot_mesh_summary`). The struct only grows, by
 * appending fields; `struct_size` says how much of it the caller knows.
 */
typedef struct lot_summary {
    /**
     * `sizeof(lot_summary)` as the caller was compiled; written by `lot_mesh_summary`.
     */
    size_t struct_size;
    /**
     * Input points.
     */
    size_t points;
    /**
     * Points left after merging duplicates.
     */
    size_t distinct_points;
    /**
     * Points merged into another (exact or near duplicates).
     */
    size_t merged_duplicates;
    /**
     * Triangles in the mesh.
     */
    size_t triangles;
    /**
     * Closed boundary loops of the mesh (0 for a closed surface).
     */
    size_t boundary_loops;
    /**
     * Edge-connected components of the mesh.
     */
    size_t components;
    /**
     * Seed triangles the front was started from.
     */
    size_t seeds;
    /**
     * Holes closed by the hole-filling stage.
     */
    size_t holes_closed;
    /**
     * Distinct points that are not vertices of the mesh.
     */
    size_t unused_points;
    /**
     * Wall time of the whole run, in seconds.
     */
    double seconds;
    /**
     * Points the denoising step left out as outliers (0 without `lot_params.denoise`).
     */
    size_t outliers;
    /**
     * Points the denoising step left out as redundant (0 without `lot_params.denoise`).
     */
    size_t thinned_points;
} lot_summary;

/**
 * Progress callback: `fraction` is the share of the current stage done, in [0, 1]; `stage` a
 * static lowercase stage name ("validate", "grid", "neighbours", "duplicates", "growth",
 * "holes", "finish"). Return 0 to continue, non-zero to cancel: the call then returns
 * `LOT_STATUS_CANCELLED` soon after. Called on the thread that called `lot_triangulate*`, at
 * least every 1% of a stage's work and every 100 ms, at most about every 20 ms. It must not
 * call back into the same triangulation, and must not throw C++ exceptions or longjmp.
 */
typedef int (*lot_progress_fn)(void *userdata, float fraction, const char *stage);

#ifdef __cplusplus
extern "C" {
#endif // __cplusplus

/**
 * Returns a static, NUL-terminated English sentence describing `status` (never NULL). Unknown
 * values give "unknown status". The string lives as long as the library is loaded.
 *
 * `status` is taken as a plain integer so that any value a caller holds is safe to pass.
 */
const char *lot_status_message(uint32_t status);

/**
 * Copies the detail of the last failure on the calling thread (for example "point 17 has a
 * non-finite x coordinate (NaN)") into `buffer` as a NUL-terminated UTF-8 string, truncated to
 * `buffer_size - 1` bytes, and returns the full length of the detail in bytes, without the NUL
 * (so a return value `>= buffer_size` means it was truncated). `buffer` may be NULL when
 * `buffer_size` is 0, to ask for the length.
 *
 * Every function returning `lot_status` replaces the detail when it fails; successful calls
 * leave it alone. A thread with no failure yet has an empty detail (returns 0).
 *
 * # Safety
 *
 * `buffer` must be NULL or point to `buffer_size` writable bytes.
 */
size_t lot_last_error_detail(char *buffer, size_t buffer_size);

/**
 * Returns the version of the loaded library as a static NUL-terminated string, "MAJOR.MINOR.PATCH"
 * (never NULL). Compare it with `LOT_VERSION_STRING` to detect a header/library mismatch.
 */
const char *lot_version_string(void);

/**
 * Fills the first `struct_size` bytes of `*params` with the defaults and sets
 * `params->struct_size = struct_size`. Call it through the `lot_params_init` inline function,
 * which passes `sizeof(lot_params)` from the caller's header. Returns
 * `LOT_STATUS_NULL_ARGUMENT` for a NULL `params` and `LOT_STATUS_INVALID_PARAMETER` for a size
 * that is not a known version of the struct (then `*params` is untouched).
 *
 * # Safety
 *
 * `params` must be NULL or point to `struct_size` writable bytes.
 */
lot_status lot_params_init_sized(struct lot_params *params, size_t struct_size);

/**
 * Releases a mesh and everything it owns. NULL is allowed and does nothing. The handle and the
 * pointer from `lot_mesh_triangles` are invalid afterwards.
 *
 * # Safety
 *
 * `mesh` must be NULL or a handle from `lot_triangulate*` not yet freed.
 */
void lot_mesh_free(struct lot_mesh *mesh);

/**
 * Returns the number of triangles of `mesh` (0 for NULL).
 *
 * # Safety
 *
 * `mesh` must be NULL or a live handle.
 */
size_t lot_mesh_triangle_count(const struct lot_mesh *mesh);

/**
 * Returns the number of input points `mesh` was made from, which is the length of the status
 * array (0 for NULL).
 *
 * # Safety
 *
 * `mesh` must be NULL or a live handle.
 */
size_t lot_mesh_point_count(const struct lot_mesh *mesh);

/**
 * Returns a borrowed pointer to the `3 * lot_mesh_triangle_count(mesh)` vertex indices of the
 * triangles, three per triangle, each an index into the caller's points, consistently
 * oriented. Valid until `lot_mesh_free(mesh)`. NULL when `mesh` is NULL or has no triangles.
 *
 * # Safety
 *
 * `mesh` must be NULL or a live handle.
 */
const uint32_t *lot_mesh_triangles(const struct lot_mesh *mesh);

/**
 * Copies the `3 * lot_mesh_triangle_count(mesh)` vertex indices into `indices`, which holds
 * `capacity` `uint32_t`. Fails with `LOT_STATUS_BUFFER_TOO_SMALL`, writing nothing, when
 * `capacity` is smaller. `indices` may be NULL when the mesh has no triangles.
 *
 * # Safety
 *
 * `mesh` must be NULL or a live handle; `indices` must be NULL or point to `capacity` writable
 * `uint32_t`.
 */
lot_status lot_mesh_copy_triangles(const struct lot_mesh *mesh, uint32_t *indices, size_t capacity);

/**
 * Copies what became of each input point: `status[i]` (a `lot_point_status` value) and, when
 * `representative` is not NULL, `representative[i]`: the point that carries point `i` in the
 * mesh (itself unless it is a duplicate, or a thinned point when denoising). Both arrays hold `capacity` entries; fails with
 * `LOT_STATUS_BUFFER_TOO_SMALL`, writing nothing, when `capacity < lot_mesh_point_count(mesh)`.
 *
 * # Safety
 *
 * `mesh` must be NULL or a live handle; `status` and `representative` must be NULL or point to
 * `capacity` writable `uint32_t` each.
 */
lot_status lot_mesh_copy_point_status(const struct lot_mesh *mesh, uint32_t *status, uint32_t *representative, size_t capacity);

/**
 * Writes the first `struct_size` bytes of the summary of `mesh` to `*summary` (setting
 * `summary->struct_size = struct_size`). Call it through the `lot_mesh_summary` inline
 * function, which passes `sizeof(lot_summary)` from the caller's header.
 *
 * # Safety
 *
 * `mesh` must be NULL or a live handle; `summary` NULL or `struct_size` writable bytes.
 */
lot_status lot_mesh_summary_sized(const struct lot_mesh *mesh, struct lot_summary *summary, size_t struct_size);

/**
 * Triangulates `n_points` points stored as packed `x y z` floats at `xyz` (3 × `n_points`
 * floats). `params` NULL means the defaults; `progress` NULL means no callback; `userdata` is
 * passed to `progress` unchanged. On success writes a new mesh to `*out` (free it with
 * `lot_mesh_free`) and returns `LOT_STATUS_OK`; on failure returns the status, leaves `*out`
 * untouched, and keeps the detail for `lot_last_error_detail`. `xyz` may be NULL only when
 * `n_points` is 0. The points are read during the call only; they are not copied into the
 * mesh.
 *
 * # Safety
 *
 * `xyz` must point to `3 * n_points` readable floats, unmodified during the call; `params` must
 * be NULL or an initialised `lot_params`; `out` must be NULL or writable.
 */
lot_status lot_triangulate(const float *xyz, size_t n_points, const struct lot_params *params, lot_progress_fn progress, void *userdata, struct lot_mesh **out);

/**
 * `lot_triangulate` for packed `x y z` doubles (3 × `n_points` doubles at `xyz`). Coordinates
 * are centred in double precision, so clouds far from the origin keep their precision.
 *
 * # Safety
 *
 * As `lot_triangulate`, with doubles.
 */
lot_status lot_triangulate_f64(const double *xyz, size_t n_points, const struct lot_params *params, lot_progress_fn progress, void *userdata, struct lot_mesh **out);

/**
 * `lot_triangulate` for interleaved vertex buffers: point `i` is the three floats at byte
 * offset `i * stride_bytes` from `xyz` (so `xyz` may point at the `x` member of the first
 * vertex of a larger vertex struct). `stride_bytes` 0 means packed (12); otherwise it must be
 * at least 12. No alignment is required.
 *
 * # Safety
 *
 * For every `i < n_points`, the 12 bytes at `(const char *)xyz + i * stride_bytes` must be
 * readable and unmodified during the call; otherwise as `lot_triangulate`.
 */
lot_status lot_triangulate_strided(const float *xyz, size_t n_points, size_t stride_bytes, const struct lot_params *params, lot_progress_fn progress, void *userdata, struct lot_mesh **out);

/**
 * `lot_triangulate_strided` for doubles: point `i` is the three doubles at byte offset
 * `i * stride_bytes` from `xyz`; `stride_bytes` 0 means packed (24), otherwise at least 24.
 *
 * # Safety
 *
 * As `lot_triangulate_strided`, with 24 readable bytes per point.
 */
lot_status lot_triangulate_strided_f64(const double *xyz, size_t n_points, size_t stride_bytes, const struct lot_params *params, lot_progress_fn progress, void *userdata, struct lot_mesh **out);

#ifdef __cplusplus
}  // extern "C"
#endif  // __cplusplus

/**
 * Fills *params with the defaults and sets params->struct_size = sizeof(lot_params).
 * Returns LOT_STATUS_NULL_ARGUMENT when params is NULL. (An inline wrapper of
 * lot_params_init_sized, so that the struct size compiled into the caller travels with it.)
 */
static inline lot_status lot_params_init(lot_params *params) {
    return lot_params_init_sized(params, sizeof(lot_params));
}

/**
 * Writes the summary counts of mesh to *summary (an inline wrapper of lot_mesh_summary_sized
 * passing sizeof(lot_summary)). Returns LOT_STATUS_NULL_ARGUMENT when mesh or summary is NULL.
 */
static inline lot_status lot_mesh_summary(const lot_mesh *mesh, lot_summary *summary) {
    return lot_mesh_summary_sized(mesh, summary, sizeof(lot_summary));
}

#endif /* LOT_H */
