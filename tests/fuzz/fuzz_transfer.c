/* fuzz_transfer.c - sw_transfer_parse on any text, then evaluated. */
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sw_transfer *tf;
    double rgba[4];
    int i, k;
    if (sw_transfer_create(fuzz_context(), &tf) != SW_OK)
        abort();
    if (sw_transfer_parse(tf, (const char *)data, size, "fuzz") == SW_OK) {
        static const double probe[] = {-1e300, -1, 0, 0.5, 1, 100, 1e300};
        for (i = 0; i < 7; i++) {
            sw_transfer_eval(tf, probe[i], rgba);
            for (k = 0; k < 4; k++)
                FUZZ_ASSERT(rgba[k] >= 0 && rgba[k] <= 1);
            FUZZ_ASSERT(sw_transfer_gradient_factor(tf, probe[i] < 0 ? 0 : probe[i]) >= 0);
        }
    }
    sw_transfer_destroy(tf);
    return 0;
}
