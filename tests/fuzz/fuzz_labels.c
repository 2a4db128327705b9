/* fuzz_labels.c - sw_labels_parse on any text; the table it makes is
   sorted, unique and found by index. */
#include <string.h>

#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sw_labels *t;
    size_t i, n;
    if (sw_labels_parse(fuzz_context(), (const char *)data, size, "fuzz", &t) != SW_OK)
        return 0;
    n = sw_labels_count(t);
    for (i = 0; i < n; i++) {
        const sw_label *l = sw_labels_at(t, i);
        FUZZ_ASSERT(l != NULL && l->index <= SW_MAX_LABEL_INDEX);
        FUZZ_ASSERT(memchr(l->name, '\0', sizeof(l->name)) != NULL && l->name[0]);
        FUZZ_ASSERT(i == 0 || sw_labels_at(t, i - 1)->index < l->index);
        FUZZ_ASSERT(sw_labels_find(t, l->index) == l);
    }
    FUZZ_ASSERT(sw_labels_at(t, n) == NULL);
    sw_labels_destroy(t);
    return 0;
}
