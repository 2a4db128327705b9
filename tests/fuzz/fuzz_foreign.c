/* fuzz_foreign.c - foreign_check on any first bytes, under a name that
   says nothing: it either names a format (SW_ERR_UNSUPPORTED, with a
   message) or passes the file on (SW_OK). */
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sw_context *ctx = fuzz_context();
    sw_status st = foreign_check(ctx, "input", data, size);
    FUZZ_ASSERT(st == SW_OK || st == SW_ERR_UNSUPPORTED);
    if (st != SW_OK)
        FUZZ_ASSERT(strstr(sw_context_error(ctx), "input is ") != NULL);
    return 0;
}
