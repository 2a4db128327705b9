/* fuzz_pvjson.c - ParaView's JSON presets (jansson, then the presets'
   checks and sampling): the first preset, then one chosen by name. */
#include "fuzz_paraview.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* what does not start like JSON goes elsewhere (fuzz_pvxml, .tf) */
    if (size == 0 || (data[0] != '[' && data[0] != '{'))
        return 0;
    fuzz_paraview(data, size, NULL);
    fuzz_paraview(data, size, "a");
    return 0;
}
