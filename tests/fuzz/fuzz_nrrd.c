/* fuzz_nrrd.c - nrrd_parse_header on any bytes. */
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    header_info h;
    if (nrrd_parse_header(fuzz_context(), (const char *)data, size, &h) == SW_OK) {
        fuzz_check_header(&h);
        FUZZ_ASSERT(h.data_file[0] != '\0' || h.data_start <= size);
    }
    return 0;
}
