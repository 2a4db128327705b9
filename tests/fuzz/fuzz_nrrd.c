/* fuzz_nrrd.c - sw_parse_nrrd_header on any bytes. */
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sw_header_info h;
    if (sw_parse_nrrd_header(fuzz_context(), (const char *)data, size, &h) == SW_OK) {
        fuzz_check_header(&h);
        FUZZ_ASSERT(h.data_file[0] != '\0' || h.data_start <= size);
    }
    return 0;
}
