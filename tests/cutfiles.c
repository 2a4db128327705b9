/*
 * cutfiles.c - see cutfiles.h.
 */
#include "cutfiles.h"

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "testutil.h"

sw_volume *cf_cut_through_file(sw_context *ctx, const sw_volume *vol, const uint32_t box[3][2],
                               const char *dir)
{
    const uint32_t nx = box[0][1] - box[0][0] + 1, ny = box[1][1] - box[1][0] + 1,
                   nz = box[2][1] - box[2][0] + 1;
    const size_t count = (size_t)nx * ny * nz;
    char header[256];
    const int hl = snprintf(header, sizeof(header),
                            "NRRD0004\ntype: uchar\ndimension: 3\nsizes: %u %u %u\n"
                            "spacings: 1 1 1\nencoding: raw\n\n",
                            nx, ny, nz);
    uint8_t *file = malloc((size_t)hl + count);
    const char *path = tu_path(dir, "cut.nrrd");
    sw_volume *out;
    uint32_t x, y, z;
    size_t i = (size_t)hl;
    assert_non_null(file);
    memcpy(file, header, (size_t)hl);
    for (z = box[2][0]; z <= box[2][1]; z++)
        for (y = box[1][0]; y <= box[1][1]; y++)
            for (x = box[0][0]; x <= box[0][1]; x++)
                file[i++] = (uint8_t)sw_volume_sample(vol, x, y, z);
    assert_int_equal(tu_write_file(path, file, (size_t)hl + count), 0);
    free(file);
    assert_int_equal(sw_volume_open(ctx, path, NULL, &out, NULL), SW_OK);
    return out;
}

int cf_shifted_max(const uint8_t *full, const uint8_t *cut, uint32_t w, int dx, int dy)
{
    static const uint8_t empty[4] = {0, 0, 0, 0};
    int worst = 0, x, y, c;
    for (y = 0; y < (int)w; y++)
        for (x = 0; x < (int)w; x++) {
            const int sx = x - dx, sy = y - dy;
            const uint8_t *a = full + 4 * ((size_t)y * w + (size_t)x);
            const uint8_t *b = sx >= 0 && sy >= 0 && sx < (int)w && sy < (int)w
                                   ? cut + 4 * ((size_t)sy * w + (size_t)sx)
                                   : empty;
            for (c = 0; c < 4; c++) {
                const int d = abs((int)a[c] - (int)b[c]);
                worst = d > worst ? d : worst;
            }
        }
    return worst;
}
