#include <lot.h>
#include <stdio.h>

int main(void) {
    float xyz[3 * 100]; /* a 10 x 10 grid in the plane z = 0 */
    for (int i = 0; i < 100; i++) { xyz[3*i] = (float)(i % 10); xyz[3*i+1] = (float)(i / 10); xyz[3*i+2] = 0; }
    lot_mesh *mesh = NULL;
    lot_status status = lot_triangulate(xyz, 100, NULL, NULL, NULL, &mesh); /* default params, no progress */
    if (status != LOT_STATUS_OK) {
        char detail[256];
        lot_last_error_detail(detail, sizeof detail);
        fprintf(stderr, "lot: %s: %s\n", lot_status_message(status), detail);
        return 1;
    }
    const uint32_t *tri = lot_mesh_triangles(mesh); /* 3 indices per triangle, valid until free */
    printf("%zu triangles, the first is %u %u %u\n", lot_mesh_triangle_count(mesh), tri[0], tri[1], tri[2]);
    lot_mesh_free(mesh);
    return 0;
}
