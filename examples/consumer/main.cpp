// A C++ consumer of an installed lot, through lot.hpp.
#include <lot.hpp>

#include <iostream>
#include <vector>

int main() {
    std::vector<double> xyz;
    for (int i = 0; i < 30; ++i) xyz.insert(xyz.end(), {double(i % 6), double(i / 6), 0.0});
    lot::Mesh mesh = lot::triangulate(xyz.data(), xyz.size() / 3);
    std::cout << "consumer (C++): " << mesh.triangle_count() << " triangles\n";
    return mesh.triangle_count() == 40 ? 0 : 1;
}
