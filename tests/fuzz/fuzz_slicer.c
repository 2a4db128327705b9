/* fuzz_slicer.c - a 3D Slicer volume property (tf_slicer_parse) on any
   text at a few spacings, then evaluated and its shading checked. */
#include "fuzz.h"
#include "tf_import.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const double spacings[] = {1.0, 0.3, 2.5};
    static const double probe[] = {-1e300, -3024, -1, 0, 0.5, 100, 3071, 1e300};
    sw_transfer *tf;
    double rgba[4], m[4];
    int i, k, s, shading;

    for (s = 0; s < 3; s++) {
        if (sw_transfer_create(fuzz_context(), &tf) != SW_OK)
            abort();
        if (tf_slicer_parse(tf, (const char *)data, size, "fuzz", spacings[s]) == SW_OK) {
            for (i = 0; i < 8; i++) {
                sw_transfer_eval(tf, probe[i], rgba);
                for (k = 0; k < 4; k++)
                    FUZZ_ASSERT(rgba[k] >= 0 && rgba[k] <= 1);
                FUZZ_ASSERT(sw_transfer_gradient_factor(tf, probe[i] < 0 ? 0 : probe[i]) >= 0);
            }
            FUZZ_ASSERT(sw_transfer_get_shading(tf, &shading, m) ==
                        (SW_TF_SHADING | SW_TF_MATERIAL));
            FUZZ_ASSERT(shading == 0 || shading == 1);
            for (k = 0; k < 4; k++)
                FUZZ_ASSERT(m[k] >= 0 && m[k] - m[k] == 0);
        }
        sw_transfer_destroy(tf);
    }
    return 0;
}
