/* fuzz_pvxml.c - ParaView's XML colour maps (expat, then the
   <ColorMap> reader and sampling): the first map, then one chosen by
   name. */
#include "fuzz_paraview.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* what does not start like XML goes elsewhere (fuzz_pvjson, .tf) */
    if (size == 0 || data[0] != '<')
        return 0;
    fuzz_paraview(data, size, NULL);
    fuzz_paraview(data, size, "a");
    return 0;
}
