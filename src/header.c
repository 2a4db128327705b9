/*
 * header.c - what the header parsers share: the defaults of an
 * header_info and the checks on the text and names they copy.
 */
#include "header.h"

#include <string.h>

void header_info_init(header_info *info, sw_file_format format)
{
    memset(info, 0, sizeof(*info));
    info->format = format;
    sw_volume_desc_init(&info->desc);
    info->encoding = SW_ENCODING_RAW;
    info->scale = 1.0;
    info->shift = 0.0;
    info->volumes = 1;
}

sw_status header_check_text(sw_context *ctx, const char *what, const char *buf, size_t len)
{
    const char *nul = len > 0 ? memchr(buf, '\0', len) : NULL;
    if (nul != NULL)
        return ctx_fail(ctx, SW_ERR_FORMAT,
                        "%s header: NUL byte at offset %zu (not a text header)", what,
                        (size_t)(nul - buf));
    return SW_OK;
}

sw_status header_set_data_file(sw_context *ctx, const char *what, lex_span name,
                               header_info *info)
{
    if (name.len == 0)
        return ctx_fail(ctx, SW_ERR_FORMAT, "%s header: empty data file name", what);
    if (name.len >= sizeof(info->data_file))
        return ctx_fail(ctx, SW_ERR_LIMIT,
                        "%s header: data file name of %zu bytes is longer than "
                        "the limit of %d",
                        what, name.len, SW_MAX_DATA_NAME - 1);
    if (memchr(name.s, '\0', name.len) != NULL)
        return ctx_fail(ctx, SW_ERR_FORMAT, "%s header: NUL byte in the data file name", what);
    memcpy(info->data_file, name.s, name.len);
    info->data_file[name.len] = '\0';
    return SW_OK;
}
