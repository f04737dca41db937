// lot.hpp: a header-only C++17 wrapper over the C ABI in lot.h.
//
// RAII handles (lot::Mesh owns a lot_mesh through std::unique_ptr with lot_mesh_free), errors
// as exceptions (lot::Error carries the lot_status and the detail sentence), and progress
// callbacks as any callable. Same threading rule as lot.h: concurrent calls on different inputs
// are safe; a Mesh may be read from several threads at once.
//
//     lot::Mesh mesh = lot::triangulate(xyz.data(), xyz.size() / 3);
//     for (lot::Triangle t : mesh.triangles()) { /* t[0], t[1], t[2] index the points */ }
//
// Licence: MIT OR Apache-2.0.

#ifndef LOT_HPP
#define LOT_HPP

#include "lot.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lot {

/// The detail of the last failure on the calling thread (see lot_last_error_detail).
inline std::string last_error_detail() {
    const std::size_t n = lot_last_error_detail(nullptr, 0);
    std::string detail(n, '\0');
    if (n > 0) {
        // writes n bytes and the terminating NUL, which std::string already provides room for
        lot_last_error_detail(&detail[0], n + 1);
    }
    return detail;
}

/// The version of the loaded library ("MAJOR.MINOR.PATCH"); compare with LOT_VERSION_STRING.
inline std::string version() { return lot_version_string(); }

/// A failed lot call: the status and the detail sentence ("point 17 has a non-finite x
/// coordinate (NaN)"). what() gives "<status message>: <detail>".
class Error : public std::runtime_error {
public:
    Error(lot_status status, std::string detail)
        : std::runtime_error(compose(status, detail)), status_(status), detail_(std::move(detail)) {}

    /// The status code the C call returned (never LOT_STATUS_OK).
    lot_status status() const noexcept { return status_; }
    /// The detail of the failure, as kept by lot_last_error_detail.
    const std::string &detail() const noexcept { return detail_; }

private:
    static std::string compose(lot_status status, const std::string &detail) {
        std::string what = lot_status_message(static_cast<std::uint32_t>(status));
        if (!detail.empty()) {
            what += ": ";
            what += detail;
        }
        return what;
    }

    lot_status status_;
    std::string detail_;
};

namespace detail {
/// Throws lot::Error for any status but LOT_STATUS_OK.
inline void check(lot_status status) {
    if (status != LOT_STATUS_OK) {
        throw Error(status, last_error_detail());
    }
}
}  // namespace detail

/// Triangulation parameters, initialised to the defaults. Change fields through raw().
class Params {
public:
    Params() { detail::check(lot_params_init(&raw_)); }

    /// The C struct, to read or change fields (leave struct_size alone).
    lot_params &raw() noexcept { return raw_; }
    /// The C struct.
    const lot_params &raw() const noexcept { return raw_; }

    /// Neighbours per point (4..=128).
    Params &k(std::uint32_t value) noexcept {
        raw_.k = value;
        return *this;
    }
    /// Worker threads; 0 means all cores.
    Params &threads(std::uint32_t value) noexcept {
        raw_.threads = value;
        return *this;
    }

private:
    lot_params raw_{};
};

/// One triangle: three indices into the caller's points.
using Triangle = std::array<std::uint32_t, 3>;

/// A borrowed, iterable view of a mesh's triangles (valid while the Mesh lives).
class TriangleRange {
public:
    /// Iterates the triangles by value.
    class iterator {
    public:
        using iterator_category = std::forward_iterator_tag;
        using value_type = Triangle;
        using difference_type = std::ptrdiff_t;
        using pointer = const Triangle *;
        using reference = Triangle;

        explicit iterator(const std::uint32_t *p) noexcept : p_(p) {}
        Triangle operator*() const noexcept { return {p_[0], p_[1], p_[2]}; }
        iterator &operator++() noexcept {
            p_ += 3;
            return *this;
        }
        iterator operator++(int) noexcept {
            iterator old = *this;
            p_ += 3;
            return old;
        }
        bool operator==(const iterator &o) const noexcept { return p_ == o.p_; }
        bool operator!=(const iterator &o) const noexcept { return p_ != o.p_; }

    private:
        const std::uint32_t *p_;
    };

    TriangleRange(const std::uint32_t *indices, std::size_t count) noexcept
        : indices_(indices), count_(indices ? count : 0) {}

    iterator begin() const noexcept { return iterator(indices_); }
    iterator end() const noexcept { return iterator(indices_ ? indices_ + 3 * count_ : nullptr); }
    std::size_t size() const noexcept { return count_; }
    bool empty() const noexcept { return count_ == 0; }
    Triangle operator[](std::size_t i) const noexcept {
        return {indices_[3 * i], indices_[3 * i + 1], indices_[3 * i + 2]};
    }

private:
    const std::uint32_t *indices_;
    std::size_t count_;
};

/// A finished triangulation, owning its lot_mesh. Movable, not copyable.
class Mesh {
public:
    /// Takes ownership of a handle from lot_triangulate* (may be NULL: an empty Mesh).
    explicit Mesh(lot_mesh *mesh) noexcept : mesh_(mesh) {}

    /// Number of triangles.
    std::size_t triangle_count() const noexcept { return lot_mesh_triangle_count(mesh_.get()); }
    /// Number of input points (the length of point_status()).
    std::size_t point_count() const noexcept { return lot_mesh_point_count(mesh_.get()); }
    /// The 3 * triangle_count() indices, borrowed (NULL when there are none).
    const std::uint32_t *indices() const noexcept { return lot_mesh_triangles(mesh_.get()); }
    /// The triangles, borrowed.
    TriangleRange triangles() const noexcept { return TriangleRange(indices(), triangle_count()); }

    /// A copy of the 3 * triangle_count() indices.
    std::vector<std::uint32_t> copy_indices() const {
        std::vector<std::uint32_t> out(3 * triangle_count());
        detail::check(lot_mesh_copy_triangles(mesh_.get(), out.data(), out.size()));
        return out;
    }

    /// What became of each input point (lot_point_status values), and for each point the point
    /// that carries it in the mesh (itself unless it is a duplicate).
    std::pair<std::vector<lot_point_status>, std::vector<std::uint32_t>> point_status() const {
        const std::size_t n = point_count();
        std::vector<std::uint32_t> status(n), representative(n);
        detail::check(lot_mesh_copy_point_status(mesh_.get(), status.data(), representative.data(), n));
        std::vector<lot_point_status> typed(n);
        for (std::size_t i = 0; i < n; ++i) {
            typed[i] = static_cast<lot_point_status>(status[i]);
        }
        return {std::move(typed), std::move(representative)};
    }

    /// The summary counts.
    lot_summary summary() const {
        lot_summary s{};
        detail::check(lot_mesh_summary(mesh_.get(), &s));
        return s;
    }

    /// The C handle, still owned by this Mesh.
    lot_mesh *get() const noexcept { return mesh_.get(); }
    /// Gives up ownership of the C handle (free it with lot_mesh_free).
    lot_mesh *release() noexcept { return mesh_.release(); }
    /// Whether this Mesh holds a handle.
    explicit operator bool() const noexcept { return mesh_ != nullptr; }

private:
    struct Free {
        void operator()(lot_mesh *m) const noexcept { lot_mesh_free(m); }
    };
    std::unique_ptr<lot_mesh, Free> mesh_;
};

/// Progress callback: fraction of the current stage done and its name; return true to go on,
/// false to cancel (the call then throws lot::Error with LOT_STATUS_CANCELLED). An exception
/// thrown by the callback cancels the run and is rethrown from the triangulate call.
using Progress = std::function<bool(float fraction, const char *stage)>;

namespace detail {
struct ProgressState {
    const Progress *progress;
    std::exception_ptr error;
};

extern "C" inline int lot_hpp_progress_trampoline(void *userdata, float fraction, const char *stage) noexcept {
    auto *state = static_cast<ProgressState *>(userdata);
    try {
        return (*state->progress)(fraction, stage) ? 0 : 1;
    } catch (...) {
        state->error = std::current_exception();
        return 1;
    }
}

template <class T, class Fn>
Mesh run(Fn c_function, const T *xyz, std::size_t n_points, std::size_t stride_bytes,
         const Params &params, const Progress &progress) {
    ProgressState state{&progress, nullptr};
    lot_mesh *out = nullptr;
    const lot_status status = c_function(xyz, n_points, stride_bytes, &params.raw(),
                                         progress ? &lot_hpp_progress_trampoline : nullptr,
                                         progress ? static_cast<void *>(&state) : nullptr, &out);
    if (state.error) {
        std::rethrow_exception(state.error);
    }
    check(status);
    return Mesh(out);
}
}  // namespace detail

/// Triangulates n_points packed x y z floats. Throws lot::Error on failure.
inline Mesh triangulate(const float *xyz, std::size_t n_points, const Params &params = Params(),
                        const Progress &progress = Progress()) {
    return detail::run(&lot_triangulate_strided, xyz, n_points, 0, params, progress);
}

/// Triangulates n_points packed x y z doubles. Throws lot::Error on failure.
inline Mesh triangulate(const double *xyz, std::size_t n_points, const Params &params = Params(),
                        const Progress &progress = Progress()) {
    return detail::run(&lot_triangulate_strided_f64, xyz, n_points, 0, params, progress);
}

/// Triangulates an interleaved float vertex buffer: point i is the 3 floats at byte offset
/// i * stride_bytes from xyz (0 means packed). Throws lot::Error on failure.
inline Mesh triangulate_strided(const float *xyz, std::size_t n_points, std::size_t stride_bytes,
                                const Params &params = Params(), const Progress &progress = Progress()) {
    return detail::run(&lot_triangulate_strided, xyz, n_points, stride_bytes, params, progress);
}

/// Triangulates an interleaved double vertex buffer (see the float overload).
inline Mesh triangulate_strided(const double *xyz, std::size_t n_points, std::size_t stride_bytes,
                                const Params &params = Params(), const Progress &progress = Progress()) {
    return detail::run(&lot_triangulate_strided_f64, xyz, n_points, stride_bytes, params, progress);
}

}  // namespace lot

#endif  // LOT_HPP
