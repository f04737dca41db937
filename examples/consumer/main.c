/* A consumer of an installed lot: triangulates a 6 x 5 grid and checks the header matches. */
#include <lot.h>
#include <stdio.h>
#include <string.h>

int main(void) {
    float xyz[3 * 30];
    lot_mesh *mesh = NULL;
    int i;
    for (i = 0; i < 30; i++) {
        xyz[3 * i] = (float)(i % 6);
        xyz[3 * i + 1] = (float)(i / 6);
        xyz[3 * i + 2] = 0.0f;
    }
    if (strcmp(lot_version_string(), LOT_VERSION_STRING) != 0) {
        fprintf(stderr, "header %s, library %s\n", LOT_VERSION_STRING, lot_version_string());
        return 1;
    }
    if (lot_triangulate(xyz, 30, NULL, NULL, NULL, &mesh) != LOT_STATUS_OK) {
        return 1;
    }
    printf("consumer: %zu triangles\n", lot_mesh_triangle_count(mesh));
    i = lot_mesh_triangle_count(mesh) == 40 ? 0 : 1;
    lot_mesh_free(mesh);
    return i;
}
