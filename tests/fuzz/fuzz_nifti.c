/* fuzz_nifti.c - nifti_parse_header on any bytes. */
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    header_info h;
    if (nifti_parse_header(fuzz_context(), data, size, &h) == SW_OK) {
        fuzz_check_header(&h);
        /* a single file's samples follow its header; a pair's .img holds
           only samples, from any whole offset */
        FUZZ_ASSERT(h.nifti_pair ? h.byte_skip <= (1u << 30) : h.byte_skip >= 348);
    }
    return 0;
}
