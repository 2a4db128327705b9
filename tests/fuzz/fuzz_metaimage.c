/* fuzz_metaimage.c - metaimage_parse_header on any bytes. */
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    header_info h;
    if (metaimage_parse_header(fuzz_context(), (const char *)data, size, &h) == SW_OK)
        fuzz_check_header(&h);
    return 0;
}
