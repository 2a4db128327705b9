/* fuzz_tf_import.c - sw_transfer_import's choice of format on any
   content under each name it tells apart, then what it read formatted
   and parsed back as the same function. */
#include "fuzz.h"

#include <stdio.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const names[] = {"f.tf", "f.vp", "f.txt", "f"};
    static const double probe[] = {-1e300, -1000, 0, 0.5, 40, 255, 1e300};
    char dir[] = "/tmp/fuzz_tf_import.XXXXXX", path[64];
    sw_transfer *tf, *back;
    double a[4], b[4];
    size_t n, i;
    FILE *f;
    char *text;

    if (mkdtemp(dir) == NULL)
        abort();
    for (n = 0; n < 4; n++) {
        snprintf(path, sizeof(path), "%s/%s", dir, names[n]);
        f = fopen(path, "wb");
        if (f == NULL || fwrite(data, 1, size, f) != size || fclose(f) != 0)
            abort();
        if (sw_transfer_create(fuzz_context(), &tf) != SW_OK)
            abort();
        if (sw_transfer_import(tf, path, NULL) == SW_OK) {
            const size_t len = sw_transfer_format(tf, NULL, 0);
            text = malloc(len + 1);
            FUZZ_ASSERT(text != NULL);
            FUZZ_ASSERT(sw_transfer_format(tf, text, len + 1) == len);
            if (sw_transfer_create(fuzz_context(), &back) != SW_OK)
                abort();
            FUZZ_ASSERT(sw_transfer_parse(back, text, len, "formatted") == SW_OK);
            for (i = 0; i < 7; i++) {
                sw_transfer_eval(tf, probe[i], a);
                sw_transfer_eval(back, probe[i], b);
                FUZZ_ASSERT(memcmp(a, b, sizeof(a)) == 0);
            }
            sw_transfer_destroy(back);
            free(text);
        }
        sw_transfer_destroy(tf);
        unlink(path);
    }
    rmdir(dir);
    return 0;
}
