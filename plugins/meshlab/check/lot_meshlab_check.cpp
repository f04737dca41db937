// The judge of the MeshLab plugin's tests. The OpenMesh harness of cpp_tests/ triangulates clouds
// itself and cannot load a mesh file, so this program does the same judging on a mesh that
// meshlabserver saved.
//
//   lot_meshlab_check mesh CLOUD.ply REFERENCE.ply MESH.ply
//       MESH (saved by meshlabserver after the filter) has the cloud's vertices in the cloud's
//       order, exactly the triangles of REFERENCE (written by the `lot` CLI on CLOUD), and
//       OpenMesh's add_face accepts every face (no complex edge or vertex, consistent
//       orientation) with no non-manifold vertex.
//   lot_meshlab_check mlx LOT.mlx
//       the filter script lists every lot parameter at lot's default (lot_params_init).
//   lot_meshlab_check make-inputs DIR
//       writes the bad inputs of the error tests: empty.ply (no vertex), faces.ply (a grid that
//       already has faces), nan.ply (a grid with a NaN at vertex 17), two.ply (2 points).
//
// Prints "N passed, M failed" and exits non-zero when anything failed.

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "lot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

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

/// A PLY file's vertex positions and triangles (ASCII or binary little-endian, any scalar
/// types; other properties and elements are skipped).
struct PlyMesh {
    std::vector<std::array<float, 3>> points;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::size_t non_triangles = 0;
};

struct Property {
    std::string name, type, count_type;  // count_type non-empty for a list
};
struct Element {
    std::string name;
    std::size_t count = 0;
    std::vector<Property> properties;
};

std::size_t type_size(const std::string &t) {
    static const std::map<std::string, std::size_t> sizes = {
        {"char", 1},  {"uchar", 1},  {"int8", 1},   {"uint8", 1},   {"short", 2},   {"ushort", 2},
        {"int16", 2}, {"uint16", 2}, {"int", 4},    {"uint", 4},    {"int32", 4},   {"uint32", 4},
        {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
    auto it = sizes.find(t);
    if (it == sizes.end()) throw std::runtime_error("PLY: unknown type " + t);
    return it->second;
}

double binary_value(std::istream &in, const std::string &t) {
    unsigned char b[8];
    const std::size_t n = type_size(t);
    if (!in.read(reinterpret_cast<char *>(b), static_cast<std::streamsize>(n))) throw std::runtime_error("PLY: truncated");
    auto get = [&](auto v) {
        std::memcpy(&v, b, sizeof v);
        return static_cast<double>(v);
    };
    if (t == "char" || t == "int8") return get(std::int8_t{});
    if (t == "uchar" || t == "uint8") return get(std::uint8_t{});
    if (t == "short" || t == "int16") return get(std::int16_t{});
    if (t == "ushort" || t == "uint16") return get(std::uint16_t{});
    if (t == "int" || t == "int32") return get(std::int32_t{});
    if (t == "uint" || t == "uint32") return get(std::uint32_t{});
    if (t == "float" || t == "float32") return get(float{});
    return get(double{});
}

double ascii_value(std::istream &in) {
    std::string word;
    if (!(in >> word)) throw std::runtime_error("PLY: truncated");
    return std::strtod(word.c_str(), nullptr);  // accepts nan/inf
}

PlyMesh read_ply(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open " + path);
    std::string line, format;
    std::vector<Element> elements;
    std::getline(in, line);
    if (line.rfind("ply", 0) != 0) throw std::runtime_error(path + ": not a PLY file");
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string word;
        words >> word;
        if (word == "end_header") break;
        if (word == "format") {
            words >> format;
        } else if (word == "element") {
            Element e;
            words >> e.name >> e.count;
            elements.push_back(e);
        } else if (word == "property" && !elements.empty()) {
            Property p;
            words >> p.type;
            if (p.type == "list") words >> p.count_type >> p.type;
            words >> p.name;
            elements.back().properties.push_back(p);
        }
    }
    const bool ascii = format == "ascii";
    if (!ascii && format != "binary_little_endian") throw std::runtime_error(path + ": unsupported format " + format);
    PlyMesh mesh;
    for (const Element &e : elements) {
        for (std::size_t i = 0; i < e.count; ++i) {
            std::array<double, 3> xyz{0, 0, 0};
            for (const Property &p : e.properties) {
                if (p.count_type.empty()) {
                    const double v = ascii ? ascii_value(in) : binary_value(in, p.type);
                    if (e.name == "vertex" && p.name.size() == 1 && p.name[0] >= 'x' && p.name[0] <= 'z') xyz[p.name[0] - 'x'] = v;
                    continue;
                }
                const auto n = static_cast<std::size_t>(ascii ? ascii_value(in) : binary_value(in, p.count_type));
                std::vector<double> list(n);
                for (double &v : list) v = ascii ? ascii_value(in) : binary_value(in, p.type);
                if (e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index")) {
                    if (n == 3) {
                        mesh.triangles.push_back({static_cast<std::uint32_t>(list[0]), static_cast<std::uint32_t>(list[1]),
                                                  static_cast<std::uint32_t>(list[2])});
                    } else {
                        ++mesh.non_triangles;
                    }
                }
            }
            if (e.name == "vertex") {
                mesh.points.push_back({static_cast<float>(xyz[0]), static_cast<float>(xyz[1]), static_cast<float>(xyz[2])});
            }
        }
    }
    return mesh;
}

/// The triangle rotated so that its smallest index comes first (orientation kept).
std::array<std::uint32_t, 3> canonical(std::array<std::uint32_t, 3> t) {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    return t;
}

/// Collects OpenMesh's error stream while alive (add_face reports complex edges/vertices there).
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

int run_mesh(const std::string &cloud_path, const std::string &reference_path, const std::string &mesh_path) {
    const PlyMesh cloud = read_ply(cloud_path), reference = read_ply(reference_path), mesh = read_ply(mesh_path);
    const std::string tag = "[" + mesh_path + "] ";
    check(mesh.non_triangles == 0, tag + std::to_string(mesh.non_triangles) + " faces are not triangles");
    check(mesh.points.size() == cloud.points.size(),
          tag + std::to_string(mesh.points.size()) + " vertices, the cloud has " + std::to_string(cloud.points.size()));
    std::size_t moved = 0;
    for (std::size_t i = 0; i < std::min(mesh.points.size(), cloud.points.size()); ++i) {
        for (int k = 0; k < 3; ++k) {
            const float a = mesh.points[i][k], b = cloud.points[i][k];
            if (!(a == b || (std::isnan(a) && std::isnan(b)))) {
                ++moved;
                break;
            }
        }
    }
    check(moved == 0, tag + std::to_string(moved) + " vertices differ from the cloud's (order or position)");
    check(!mesh.triangles.empty(), tag + "the mesh has triangles");
    check(mesh.triangles.size() == reference.triangles.size(),
          tag + std::to_string(mesh.triangles.size()) + " triangles, the lot CLI made " + std::to_string(reference.triangles.size()));
    auto sorted = [](const std::vector<std::array<std::uint32_t, 3>> &ts) {
        std::vector<std::array<std::uint32_t, 3>> out;
        for (auto t : ts) out.push_back(canonical(t));
        std::sort(out.begin(), out.end());
        return out;
    };
    check(sorted(mesh.triangles) == sorted(reference.triangles), tag + "the same triangles, same orientation, as the lot CLI");

    using TriMesh = OpenMesh::TriMesh_ArrayKernelT<>;
    TriMesh om;
    std::vector<TriMesh::VertexHandle> vh;
    for (const auto &p : mesh.points) vh.push_back(om.add_vertex(TriMesh::Point(p[0], p[1], p[2])));
    std::size_t rejected = 0;
    std::string errors;
    {
        OmerrCapture capture;
        for (const auto &t : mesh.triangles) {
            if (t[0] >= vh.size() || t[1] >= vh.size() || t[2] >= vh.size()) {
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
    check(rejected == 0, tag + std::to_string(rejected) + " faces rejected by OpenMesh add_face: " + errors);
    check(errors.empty(), tag + "OpenMesh reported: " + errors);
    check(non_manifold == 0, tag + std::to_string(non_manifold) + " non-manifold vertices");
    std::printf("meshlab: %s: vertices %zu, triangles %zu (lot CLI %zu), OpenMesh rejected %zu, non-manifold %zu\n",
                mesh_path.c_str(), mesh.points.size(), mesh.triangles.size(), reference.triangles.size(), rejected,
                non_manifold);
    return 0;
}

int run_mlx(const std::string &path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    std::stringstream text;
    text << in.rdbuf();
    const std::string xml = text.str();
    check(xml.find("<filter name=\"Surface Reconstruction: Local Optimum Triangulation\">") != std::string::npos,
          "the script applies the lot filter");
    std::map<std::string, std::pair<std::string, std::string>> params;  // name -> (type, value)
    const std::regex param("<Param\\s([^>]*)/>");
    const std::regex attribute("(\\w+)=\"([^\"]*)\"");
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), param); it != std::sregex_iterator(); ++it) {
        std::map<std::string, std::string> a;
        const std::string attrs = (*it)[1];
        for (auto jt = std::sregex_iterator(attrs.begin(), attrs.end(), attribute); jt != std::sregex_iterator(); ++jt) {
            a[(*jt)[1]] = (*jt)[2];
        }
        check(!a["description"].empty() && !a["tooltip"].empty(), "parameter " + a["name"] + " has a description and a tooltip");
        params[a["name"]] = {a["type"], a["value"]};
    }
    lot_params d;
    check(lot_params_init(&d) == LOT_STATUS_OK, "lot_params_init");
    auto expect_int = [&](const std::string &name, double value) {
        const auto &p = params[name];
        check(p.first == "RichInt" && std::strtod(p.second.c_str(), nullptr) == value,
              "mlx " + name + " = " + p.second + " (" + p.first + "), lot's default is " + std::to_string(value));
    };
    auto expect_float = [&](const std::string &name, float value) {
        const auto &p = params[name];
        // MeshLab reads the value with QString::toFloat: it must give lot's float exactly
        check(p.first == "RichFloat" && std::strtof(p.second.c_str(), nullptr) == value,
              "mlx " + name + " = " + p.second + " (" + p.first + "), lot's default is " + std::to_string(value));
    };
    auto expect_bool = [&](const std::string &name, bool value) {
        const auto &p = params[name];
        check(p.first == "RichBool" && p.second == (value ? "true" : "false"),
              "mlx " + name + " = " + p.second + " (" + p.first + "), default " + (value ? "true" : "false"));
    };
    expect_int("k", d.k);
    expect_float("max_normal_angle_deg", d.max_normal_angle_deg);
    expect_float("min_edge_distance_ratio", d.min_edge_distance_ratio);
    expect_float("max_edge_distance_ratio", d.max_edge_distance_ratio);
    expect_float("duplicate_tolerance", d.duplicate_tolerance);
    expect_int("max_hole_edges", d.max_hole_edges);
    expect_bool("reseed", d.reseed != 0);
    expect_int("threads", d.threads);
    expect_int("max_points", static_cast<double>(d.max_points));
    expect_bool("denoise", d.denoise != 0);
    expect_bool("new_layer", false);
    check(params.size() == 11, "the script has the filter's 11 parameters, found " + std::to_string(params.size()));
    std::printf("mlx: %s: %zu parameters\n", path.c_str(), params.size());
    return 0;
}

void write_ply(const std::string &path, const std::vector<std::array<float, 3>> &points,
               const std::vector<std::array<std::uint32_t, 3>> &faces) {
    std::ofstream out(path, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\ncomment lot_meshlab_check make-inputs\nelement vertex "
        << points.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
    if (!faces.empty()) out << "element face " << faces.size() << "\nproperty list uchar int vertex_indices\n";
    out << "end_header\n";
    for (const auto &p : points) out.write(reinterpret_cast<const char *>(p.data()), 12);
    for (const auto &f : faces) {
        const unsigned char three = 3;
        out.write(reinterpret_cast<const char *>(&three), 1);
        for (std::uint32_t i : f) {
            const std::int32_t v = static_cast<std::int32_t>(i);
            out.write(reinterpret_cast<const char *>(&v), 4);
        }
    }
    check(static_cast<bool>(out), "write " + path);
}

int run_make_inputs(const std::string &dir) {
    std::vector<std::array<float, 3>> grid;
    for (int i = 0; i < 100; ++i) grid.push_back({static_cast<float>(i % 10), static_cast<float>(i / 10), 0.0f});
    std::vector<std::array<std::uint32_t, 3>> faces;
    for (std::uint32_t y = 0; y + 1 < 10; ++y)
        for (std::uint32_t x = 0; x + 1 < 10; ++x) {
            const std::uint32_t a = 10 * y + x;
            faces.push_back({a, a + 1, a + 11});
            faces.push_back({a, a + 11, a + 10});
        }
    write_ply(dir + "/empty.ply", {}, {});
    write_ply(dir + "/faces.ply", grid, faces);
    auto nan = grid;
    nan[17][2] = std::numeric_limits<float>::quiet_NaN();
    write_ply(dir + "/nan.ply", nan, {});
    write_ply(dir + "/two.ply", {grid[0], grid[1]}, {});
    write_ply(dir + "/grid.ply", grid, {});
    return 0;
}

}  // namespace

int main(int argc, char **argv) {
    const std::string mode = argc > 1 ? argv[1] : "";
    try {
        if (mode == "mesh" && argc == 5) {
            run_mesh(argv[2], argv[3], argv[4]);
        } else if (mode == "mlx" && argc == 3) {
            run_mlx(argv[2]);
        } else if (mode == "make-inputs" && argc == 3) {
            run_make_inputs(argv[2]);
        } else {
            std::cerr << "usage: lot_meshlab_check mesh CLOUD.ply REFERENCE.ply MESH.ply | mlx LOT.mlx | make-inputs DIR\n";
            return 2;
        }
    } catch (const std::exception &e) {
        check(false, std::string("exception: ") + e.what());
    }
    std::printf("%s: %d passed, %d failed\n", mode.c_str(), passed, failed);
    return failed == 0 ? 0 : 1;
}
