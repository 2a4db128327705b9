/*
 * header.h - what the header parsers (nrrd.c, metaimage.c, nifti.c,
 * rawname.c) share with each other and with open.c. Internal.
 */
#ifndef SW_HEADER_H
#define SW_HEADER_H

#include "context.h"
#include "lex.h"

/* Defaults: unknown format, uint8 little endian, spacing 1, raw encoding,
   samples in the same file from byte 0, scale 1, shift 0. */
void header_info_init(sw_header_info *info, sw_file_format format);

/* Copy a data file name into info->data_file; fails (recording why) on
   an empty or too long name or one with a NUL byte. */
sw_status header_set_data_file(sw_context *ctx, const char *what, lex_span name,
                               sw_header_info *info);

/* Refuse a text header that holds a NUL byte (before any parsing, so that
   no string function can be fooled by one). */
sw_status header_check_text(sw_context *ctx, const char *what, const char *buf, size_t len);

#endif /* SW_HEADER_H */
