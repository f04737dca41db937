// A minimal reader for the test clouds: binary little-endian PLY whose first element is
// `vertex` with fixed-size properties including float x, y, z (see shared/data/MANIFEST.md).
// The vertex records are kept as they are in the file, so the harness can hand them to lot
// through the strided entry point without copying.

#ifndef LOT_CPP_TESTS_PLY_HPP
#define LOT_CPP_TESTS_PLY_HPP

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ply {

struct Cloud {
    std::size_t n_points = 0;
    std::size_t stride = 0;      // bytes per vertex record
    std::size_t x_offset = 0;    // byte offset of float x in a record (y, z follow)
    std::vector<unsigned char> records;

    const float *xyz() const { return reinterpret_cast<const float *>(records.data() + x_offset); }
    /// Point i as three floats.
    void point(std::size_t i, float out[3]) const {
        std::memcpy(out, records.data() + i * stride + x_offset, 3 * sizeof(float));
    }
};

inline std::size_t type_size(const std::string &t) {
    static const std::map<std::string, std::size_t> sizes = {
        {"char", 1},   {"uchar", 1},  {"int8", 1},    {"uint8", 1},   {"short", 2},
        {"ushort", 2}, {"int16", 2},  {"uint16", 2},  {"int", 4},     {"uint", 4},
        {"int32", 4},  {"uint32", 4}, {"float", 4},   {"float32", 4}, {"double", 8},
        {"float64", 8}};
    auto it = sizes.find(t);
    if (it == sizes.end()) throw std::runtime_error("PLY: unknown property type " + t);
    return it->second;
}

inline Cloud read(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open " + path);
    std::string line;
    std::getline(in, line);
    if (line.rfind("ply", 0) != 0) throw std::runtime_error(path + ": not a PLY file");
    Cloud cloud;
    bool in_vertex = false, seen_vertex = false, little_endian = false;
    std::size_t offset = 0;
    long x = -1, y = -1, z = -1;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string word;
        words >> word;
        if (word == "end_header") break;
        if (word == "format") {
            std::string format;
            words >> format;
            little_endian = format == "binary_little_endian";
        } else if (word == "element") {
            std::string name;
            std::size_t count = 0;
            words >> name >> count;
            if (!seen_vertex && name != "vertex") throw std::runtime_error(path + ": vertex is not the first element");
            in_vertex = name == "vertex" && !seen_vertex;
            if (in_vertex) cloud.n_points = count;
            seen_vertex = true;
        } else if (word == "property" && in_vertex) {
            std::string type, name;
            words >> type;
            if (type == "list") throw std::runtime_error(path + ": list property in vertex");
            words >> name;
            const bool is_float = type == "float" || type == "float32";
            if (name == "x" && is_float) x = static_cast<long>(offset);
            if (name == "y" && is_float) y = static_cast<long>(offset);
            if (name == "z" && is_float) z = static_cast<long>(offset);
            offset += type_size(type);
        }
    }
    if (!little_endian) throw std::runtime_error(path + ": not binary_little_endian");
    if (x < 0 || y != x + 4 || z != x + 8) throw std::runtime_error(path + ": no consecutive float x y z");
    cloud.stride = offset;
    cloud.x_offset = static_cast<std::size_t>(x);
    cloud.records.resize(cloud.n_points * cloud.stride);
    in.read(reinterpret_cast<char *>(cloud.records.data()), static_cast<std::streamsize>(cloud.records.size()));
    if (!in) throw std::runtime_error(path + ": truncated vertex data");
    return cloud;
}

}  // namespace ply

#endif
