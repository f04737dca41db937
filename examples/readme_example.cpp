#include <lot.hpp>

#include <iostream>
#include <vector>

int main() {
    std::vector<float> xyz;  // a 10 x 10 grid in the plane z = 0
    for (int i = 0; i < 100; ++i) xyz.insert(xyz.end(), {float(i % 10), float(i / 10), 0.0f});
    try {
        lot::Params params;  // the defaults
        params.threads(2);
        lot::Mesh mesh = lot::triangulate(xyz.data(), xyz.size() / 3, params,
                                          [](float fraction, const char *stage) {
                                              std::clog << stage << ' ' << fraction << '\n';
                                              return true;  // false cancels
                                          });
        std::cout << mesh.triangle_count() << " triangles, "
                  << mesh.summary().boundary_loops << " boundary loop(s)\n";
        for (lot::Triangle t : mesh.triangles()) std::cout << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    } catch (const lot::Error &e) {
        std::cerr << "lot: " << e.what() << '\n';
        return 1;
    }
}
