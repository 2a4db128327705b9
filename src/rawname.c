/*
 * rawname.c - the Open SciVis naming convention for raw volumes:
 *
 *     NAME_WxHxD_TYPE.raw        e.g. skull_256x256x256_uint8.raw
 *
 * little endian, x fastest. NAME may itself hold underscores; the last
 * two '_'-separated parts are the dims and the type.
 */
#include "header.h"

#include <string.h>

sw_status rawname_parse(sw_context *ctx, const char *path, sw_volume_desc *out)
{
    const char *base, *end, *us_type, *p;
    char type_name[16];
    uint32_t dims[3];
    sw_scalar_type type;
    lex_span dimspan, t;
    size_t n;
    int i;

    if (ctx == NULL)
        return SW_ERR_INVALID;
    if (path == NULL || out == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "rawname_parse: NULL argument");
    base = strrchr(path, '/');
    base = base != NULL ? base + 1 : path;
    n = strlen(base);
    if (n < 4 || strcmp(base + n - 4, ".raw") != 0)
        return ctx_fail(ctx, SW_ERR_FORMAT,
                        "%s: the name does not end in .raw, so it gives no "
                        "dims (use NAME_WxHxD_TYPE.raw or --dims)",
                        path);
    end = base + n - 4;
    us_type = NULL;
    for (p = end; p > base; p--)
        if (p[-1] == '_') {
            us_type = p - 1;
            break;
        }
    if (us_type == NULL || (size_t)(end - us_type - 1) >= sizeof(type_name))
        goto misfit;
    memcpy(type_name, us_type + 1, (size_t)(end - us_type - 1));
    type_name[end - us_type - 1] = '\0';
    if (sw_scalar_parse(type_name, &type) != SW_OK)
        goto misfit;
    for (p = us_type; p > base; p--)
        if (p[-1] == '_')
            break;
    if (p == base || p - 1 == base) /* no NAME_ part, or an empty NAME */
        goto misfit;
    dimspan.s = p;
    dimspan.len = (size_t)(us_type - p);
    for (i = 0; i < 3; i++) {
        const char *x = memchr(dimspan.s, 'x', dimspan.len);
        uint64_t v;
        if (i < 2 && x == NULL)
            goto misfit;
        if (i == 2 && x != NULL)
            goto misfit;
        t.s = dimspan.s;
        t.len = i < 2 ? (size_t)(x - dimspan.s) : dimspan.len;
        if (!lex_u64(t, UINT64_MAX, &v) || v == 0)
            goto misfit;
        if (v > SW_MAX_DIM)
            return ctx_fail(ctx, SW_ERR_LIMIT,
                            "%s: dimension %llu in the name is above the limit "
                            "of %u voxels per axis",
                            path, (unsigned long long)v, SW_MAX_DIM);
        dims[i] = (uint32_t)v;
        if (i < 2) {
            dimspan.len -= t.len + 1;
            dimspan.s = x + 1;
        }
    }
    memcpy(out->dims, dims, sizeof(dims));
    out->type = type;
    return SW_OK;

misfit:
    return ctx_fail(ctx, SW_ERR_FORMAT,
                    "%s: the name is not NAME_WxHxD_TYPE.raw (such as "
                    "skull_256x256x256_uint8.raw), so it gives no dims; use "
                    "--dims",
                    path);
}
