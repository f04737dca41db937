// The MeshLab 2020.09 filter over lot's C ABI; see filter_lot.h.

#include "filter_lot.h"

#include <lot.hpp>

#include <vcg/complex/algorithms/update/bounding.h>
#include <vcg/complex/algorithms/update/normal.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <new>
#include <type_traits>
#include <vector>

static_assert(std::is_same<Scalarm, float>::value,
              "build with MESHLAB_SCALAR=float, as Debian's MeshLab 2020.09 is (double compiles, then crashes)");

namespace {

const char *const kFilterName = "Surface Reconstruction: Local Optimum Triangulation";

/// lot's stages in the order they run, with their share of MeshLab's progress bar (percent)
/// and the message shown beside it. "denoise" runs only with the Denoise parameter, and then the
/// first four stages run again on the points it kept (the bar does not go back for them).
struct Stage {
    const char *name;
    int begin;
    int end;
    const char *message;
};
const Stage kStages[] = {
    {"validate", 0, 2, "lot: checking the points"},
    {"grid", 2, 6, "lot: building the spatial grid"},
    {"neighbours", 6, 25, "lot: finding nearest neighbours"},
    {"duplicates", 25, 30, "lot: merging duplicate points"},
    {"denoise", 30, 35, "lot: leaving out outliers, thinning overlapping scans"},
    {"growth", 35, 90, "lot: growing the mesh"},
    {"holes", 90, 96, "lot: closing small holes"},
    {"finish", 96, 99, "lot: orienting and counting"},
};

/// The parameter names, shared by initParameterSet, applyFilter and lot.mlx. They are lot's own
/// field names (lot_params in lot.h, the CLI's flags with '-' for '_').
namespace name {
const char *const k = "k";
const char *const max_normal_angle_deg = "max_normal_angle_deg";
const char *const min_edge_distance_ratio = "min_edge_distance_ratio";
const char *const max_edge_distance_ratio = "max_edge_distance_ratio";
const char *const duplicate_tolerance = "duplicate_tolerance";
const char *const max_hole_edges = "max_hole_edges";
const char *const reseed = "reseed";
const char *const threads = "threads";
const char *const max_points = "max_points";
const char *const denoise = "denoise";
const char *const new_layer = "new_layer";
}  // namespace name

/// MeshLab's float fields show 6 significant digits, so a default of 1/3 comes back from the
/// dialog (or a saved script) as 0.333333. A value within 1e-5 (relative) of lot's default is
/// taken as the default itself, so the filter with untouched fields gives the same mesh as the
/// `lot` command line.
float snap_to_default(float value, float lot_default) {
    if (lot_default != 0.0f && std::fabs(value - lot_default) <= 1e-5f * std::fabs(lot_default)) {
        return lot_default;
    }
    return value;
}

}  // namespace

FilterLotPlugin::FilterLotPlugin() {
    typeList << FP_LOT;
    for (FilterIDType type : types()) {
        actionList << new QAction(filterName(type), this);
    }
}

QString FilterLotPlugin::pluginName() const { return "FilterLot"; }

QString FilterLotPlugin::filterName(FilterIDType filter) const {
    return filter == FP_LOT ? QString(kFilterName) : QString();
}

QString FilterLotPlugin::filterInfo(FilterIDType filter) const {
    if (filter != FP_LOT) return QString();
    return QString(
               "Triangulates the vertices of the current layer (a point cloud: no normals or radius "
               "needed) with <b>lot</b>, local optimum triangulation. The mesh grows from a seed "
               "triangle, edge by edge, taking for each boundary edge the locally best of its "
               "k nearest neighbours under the paper's four constraints; small holes are closed "
               "at the end.<br><br>"
               "The result is edge- and vertex-manifold (no bowties) and consistently oriented; "
               "its vertices are the layer's vertices, in their order, with their colours, "
               "normals and quality. Points that no valid triangle reaches stay as unreferenced "
               "vertices; (near-)duplicate points are merged into the first one. With <i>Denoise "
               "raw scans</i> (off by default), off-surface outliers and the points of "
               "overlapping scans thinned to one layer stay as unreferenced vertices too.<br><br>"
               "Every parameter is lot's, with lot's default; untouched, the filter gives the "
               "same triangles as the <tt>lot</tt> command line. lot %1.<br><br>"
               "See: <i>Wang et al.</i>, <b>\"Local Optimum Triangulation for Unorganized Points "
               "Cloud\"</b>.")
        .arg(lot_version_string());
}

MeshFilterInterface::FilterClass FilterLotPlugin::getClass(QAction *) {
    // Not Generic: MeshLab 2020.09 refuses to load a plugin with a Generic filter.
    return MeshFilterInterface::FilterClass(MeshFilterInterface::Remeshing | MeshFilterInterface::PointSet);
}

MeshFilterInterface::FILTER_ARITY FilterLotPlugin::filterArity(QAction *) const { return SINGLE_MESH; }

int FilterLotPlugin::getPreConditions(QAction *) const {
    // MM_NONE: an empty layer or one with faces reaches applyFilter, which explains what is
    // wrong, instead of a greyed-out menu entry.
    return MeshModel::MM_NONE;
}

int FilterLotPlugin::postCondition(QAction *) const {
    return MeshModel::MM_VERTNUMBER | MeshModel::MM_FACENUMBER | MeshModel::MM_FACENORMAL |
           MeshModel::MM_VERTNORMAL | MeshModel::MM_FACEFLAG;
}

void FilterLotPlugin::initParameterSet(QAction *action, MeshModel &, RichParameterList &parameters) {
    if (ID(action) != FP_LOT) return;
    lot_params d;
    if (lot_params_init(&d) != LOT_STATUS_OK) return;  // cannot happen: a non-NULL params
    parameters.addParam(RichInt(name::k, static_cast<int>(d.k), "Neighbours (k)",
        "Neighbours per point (the paper's K). The candidates for a boundary edge are the union of "
        "its two endpoints' k nearest neighbours. The default covers the first two rings of a "
        "regular sampling plus slack for irregular clouds; larger k costs time linearly. Range 4..128."));
    parameters.addParam(RichFloat(name::max_normal_angle_deg, d.max_normal_angle_deg, "Max normal angle (degrees)",
        "Largest angle between the normal of a new triangle and the normal of the triangle across "
        "the expanded edge (the paper's constraint 1, 60 degrees). Range (0, 180)."));
    parameters.addParam(RichFloat(name::min_edge_distance_ratio, d.min_edge_distance_ratio, "Min distance to the edge (x edge length)",
        "Lower bound of a candidate point's distance to the edge, as a multiple of the edge length "
        "(the paper's k1 = 1/3). Range (0, max distance to the edge)."));
    parameters.addParam(RichFloat(name::max_edge_distance_ratio, d.max_edge_distance_ratio, "Max distance to the edge (x edge length)",
        "Upper bound of a candidate point's distance to the edge, as a multiple of the edge length "
        "(the paper's k2 = 3). lot retries open edges with this band widened 2x. Range (min distance to the edge, 100]."));
    parameters.addParam(RichFloat(name::duplicate_tolerance, d.duplicate_tolerance, "Duplicate tolerance (x local spacing)",
        "Points closer than this fraction of their local spacing (estimated from the k-NN radius) "
        "are merged into the first one before meshing; exact duplicates are always merged. Range [0, 0.1]."));
    parameters.addParam(RichInt(name::max_hole_edges, static_cast<int>(d.max_hole_edges), "Max hole size (edges)",
        "Boundary loops of at most this many edges are closed at the end, when that keeps the mesh "
        "manifold and the rules hold; 3-edge loops are always tried. Range 3..1000."));
    parameters.addParam(RichBool(name::reseed, d.reseed != 0, "Re-seed",
        "Seed again from the next unused point when a front is exhausted, so that every part of "
        "the cloud is meshed. Off reproduces the paper's single seed (one connected piece)."));
    parameters.addParam(RichInt(name::threads, static_cast<int>(d.threads), "Threads",
        "Worker threads for the parallel stages; 0 means all cores. The mesh does not depend on it."));
    parameters.addParam(RichInt(name::max_points, static_cast<int>(d.max_points), "Max points",
        "Refuse layers with more vertices than this (an error instead of a long run); 0 means no limit."));
    parameters.addParam(RichBool(name::denoise, d.denoise != 0, "Denoise raw scans",
        "Leave off-surface outliers out and thin overlapping scans to one layer; points are chosen, "
        "never moved (the left-out points stay as unreferenced vertices). For raw multi-scan clouds; "
        "off by default, since on a clean cloud it can only thin sharply curved regions."));
    parameters.addParam(RichBool(name::new_layer, false, "Create a new layer",
        "Off: the triangles are added to the current layer, whose vertices stay as they are. "
        "On: a new layer \"<name> (lot)\" gets a copy of the vertices and the triangles, and the "
        "current layer is left untouched; this also triangulates the vertices of a layer that "
        "already has faces (they are ignored)."));
}

bool FilterLotPlugin::fail(const QString &message) {
    errorMessage = message;
    // meshlabserver prints the log but not errorMsg(): log it too.
    Log(GLLogStream::WARNING, qUtf8Printable(message));
    return false;
}

bool FilterLotPlugin::applyFilter(QAction *action, MeshDocument &md, const RichParameterList &parameters,
                                  vcg::CallBackPos *cb) {
    errorMessage.clear();
    if (ID(action) != FP_LOT) return fail("unknown filter");
    // Nothing may escape into MeshLab: a user's unsaved work is at stake.
    try {
        return triangulate(md, parameters, cb);
    } catch (const std::bad_alloc &) {
        return fail("lot: out of memory");
    } catch (const std::exception &e) {
        return fail(QString("lot: %1").arg(e.what()));
    } catch (...) {
        return fail("lot: unknown error");
    }
}

bool FilterLotPlugin::triangulate(MeshDocument &md, const RichParameterList &parameters, vcg::CallBackPos *cb) {
    MeshModel *source = md.mm();
    if (source == nullptr) return fail("lot: there is no current layer: open a point cloud first.");
    const QString label = source->label();
    CMeshO &cloud = source->cm;
    const bool new_layer = parameters.getBool(name::new_layer);
    if (cloud.vn <= 0) {
        return fail(QString("lot: layer \"%1\" has no vertices: lot needs a point cloud of at least 3 "
                            "distinct points.").arg(label));
    }
    if (cloud.fn > 0 && !new_layer) {
        return fail(QString("lot: layer \"%1\" already has %2 faces. lot triangulates point clouds: "
                            "turn on \"Create a new layer\" to triangulate its vertices into a new "
                            "layer, or delete the faces first.").arg(label).arg(cloud.fn));
    }

    // The live vertices, in order: lot's point i is the i-th vertex MeshLab shows and saves.
    std::vector<CMeshO::VertexPointer> vertices;
    vertices.reserve(static_cast<std::size_t>(cloud.vn));
    for (CMeshO::VertexType &v : cloud.vert) {
        if (!v.IsD()) vertices.push_back(&v);
    }
    std::vector<float> xyz;
    xyz.reserve(3 * vertices.size());
    for (const CMeshO::VertexType *v : vertices) {
        xyz.insert(xyz.end(), {v->cP()[0], v->cP()[1], v->cP()[2]});
    }

    lot::Params params;
    lot_params &raw = params.raw();
    const lot_params defaults = raw;
    struct IntParameter {
        const char *name;
        std::uint32_t *u32;
        std::size_t *size;
    };
    for (const IntParameter &p : {IntParameter{name::k, &raw.k, nullptr},
                                  IntParameter{name::max_hole_edges, &raw.max_hole_edges, nullptr},
                                  IntParameter{name::threads, &raw.threads, nullptr},
                                  IntParameter{name::max_points, nullptr, &raw.max_points}}) {
        const int value = parameters.getInt(p.name);
        if (value < 0) return fail(QString("lot: parameter `%1` is %2; it must not be negative.").arg(p.name).arg(value));
        if (p.u32) *p.u32 = static_cast<std::uint32_t>(value);
        if (p.size) *p.size = static_cast<std::size_t>(value);
    }
    raw.max_normal_angle_deg = snap_to_default(parameters.getFloat(name::max_normal_angle_deg), defaults.max_normal_angle_deg);
    raw.min_edge_distance_ratio = snap_to_default(parameters.getFloat(name::min_edge_distance_ratio), defaults.min_edge_distance_ratio);
    raw.max_edge_distance_ratio = snap_to_default(parameters.getFloat(name::max_edge_distance_ratio), defaults.max_edge_distance_ratio);
    raw.duplicate_tolerance = snap_to_default(parameters.getFloat(name::duplicate_tolerance), defaults.duplicate_tolerance);
    raw.reseed = parameters.getBool(name::reseed) ? 1 : 0;
    raw.denoise = parameters.getBool(name::denoise) ? 1 : 0;

    // lot's per-stage fraction -> one 0..100 bar with the stage's name. vcg::CallBackPos has no
    // user data: the lambda carries cb. A callback returning false cancels. The bar never goes
    // back: after "denoise" the first stages run again, on the points it kept.
    int shown = 0;
    const lot::Progress progress = [cb, &shown](float fraction, const char *stage) {
        if (cb == nullptr) return true;
        for (const Stage &s : kStages) {
            if (std::strcmp(s.name, stage) == 0) {
                const int percent = s.begin + static_cast<int>(fraction * static_cast<float>(s.end - s.begin));
                shown = std::max(shown, percent);
                return cb(shown, s.message);
            }
        }
        return cb(shown, stage);
    };

    lot::Mesh mesh(nullptr);
    try {
        mesh = lot::triangulate(xyz.data(), vertices.size(), params, progress);
    } catch (const lot::Error &e) {
        if (e.status() == LOT_STATUS_CANCELLED) return fail("lot: cancelled; the layer is unchanged.");
        return fail(QString("lot could not triangulate layer \"%1\" (%2 vertices): %3")
                        .arg(label).arg(vertices.size()).arg(QString::fromUtf8(e.what())));
    }
    xyz = std::vector<float>();
    if (cb) cb(99, "lot: writing the faces");

    MeshModel *target = source;
    if (new_layer) {
        target = md.addNewMesh("", label + " (lot)", true);
        target->updateDataMask(source);
        target->clearDataMask(MeshModel::MM_FACEFACETOPO | MeshModel::MM_VERTFACETOPO);
        CMeshO &copy = target->cm;
        auto v = vcg::tri::Allocator<CMeshO>::AddVertices(copy, vertices.size());
        for (std::size_t i = 0; i < vertices.size(); ++i, ++v) {
            v->ImportData(*vertices[i]);
            vertices[i] = &*v;
        }
        copy.Tr = cloud.Tr;
        copy.shot = cloud.shot;
    }
    CMeshO &out = target->cm;
    bool had_normals = false;
    for (const CMeshO::VertexPointer v : vertices) {
        const float n = v->cN().Norm();
        if (std::isfinite(n) && n > 0.0f) {
            had_normals = true;
            break;
        }
    }
    auto f = vcg::tri::Allocator<CMeshO>::AddFaces(out, mesh.triangle_count());
    for (lot::Triangle t : mesh.triangles()) {
        f->V(0) = vertices[t[0]];
        f->V(1) = vertices[t[1]];
        f->V(2) = vertices[t[2]];
        ++f;
    }
    vcg::tri::UpdateNormal<CMeshO>::PerFaceNormalized(out);
    if (!had_normals) {
        // a bare cloud: normals from the faces, so that MeshLab can shade the mesh
        vcg::tri::UpdateNormal<CMeshO>::PerVertexNormalizedPerFaceNormalized(out);
    }
    vcg::tri::UpdateBounding<CMeshO>::Box(out);
    // adjacency MeshLab keeps is now stale: updateDataMask recomputes what is enabled
    if (target->hasDataMask(MeshModel::MM_FACEFACETOPO)) target->updateDataMask(MeshModel::MM_FACEFACETOPO);
    if (target->hasDataMask(MeshModel::MM_VERTFACETOPO)) target->updateDataMask(MeshModel::MM_VERTFACETOPO);

    const lot_summary s = mesh.summary();
    // with Denoise, what it left out (unreferenced vertices, like the unused points)
    const QByteArray left_out = raw.denoise
        ? QString(", %1 outliers, %2 thinned").arg(s.outliers).arg(s.thinned_points).toUtf8()
        : QByteArray();
    Log("lot %s: %zu triangles on %zu points (%zu merged as duplicates, %zu unused%s), %zu boundary loops, "
        "%zu components, %zu seeds, %zu holes closed, %.2f s",
        lot_version_string(), s.triangles, s.points, s.merged_duplicates, s.unused_points, left_out.constData(),
        s.boundary_loops, s.components, s.seeds, s.holes_closed, s.seconds);
    if (cb) cb(100, "lot: done");
    return true;
}

MESHLAB_PLUGIN_NAME_EXPORTER(FilterLotPlugin)
