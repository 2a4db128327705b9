/* fuzz_metaimage.c - sw_parse_metaimage_header on any bytes. */
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sw_header_info h;
    if (sw_parse_metaimage_header(fuzz_context(), (const char *)data, size, &h) == SW_OK)
        fuzz_check_header(&h);
    return 0;
}
