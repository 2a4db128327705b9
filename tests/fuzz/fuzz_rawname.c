/* fuzz_rawname.c - rawname_parse on any file name (the bytes up to the
   first NUL, at most 4095). */
#include <string.h>

#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char name[4096];
    sw_volume_desc d;
    size_t n = size < sizeof(name) - 1 ? size : sizeof(name) - 1;
    memcpy(name, data, n);
    name[n] = '\0';
    sw_volume_desc_init(&d);
    if (rawname_parse(fuzz_context(), name, &d) == SW_OK) {
        int i;
        FUZZ_ASSERT(sw_scalar_size(d.type) != 0);
        for (i = 0; i < 3; i++)
            FUZZ_ASSERT(d.dims[i] >= 1 && d.dims[i] <= SW_MAX_DIM);
    }
    return 0;
}
