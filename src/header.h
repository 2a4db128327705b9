/*
 * header.h - the header parsers (nrrd.c, metaimage.c, nifti.c, rawname.c)
 * and the description of a file they fill, which open.c follows to the
 * samples. Internal: sw_volume_open hands a caller only an sw_file_info.
 */
#ifndef SW_HEADER_H
#define SW_HEADER_H

#include "context.h"
#include "lex.h"

/*
 * Where a header says the samples are, read in this order:
 *   1. the data file: data_file, resolved against the header's folder,
 *      or the header's own file when data_file is "";
 *   2. skip data_start bytes of it (the header text of an attached file,
 *      MetaImage HeaderSize), then line_skip lines (NRRD);
 *   3. decode the rest with encoding;
 *   4. skip byte_skip bytes of the decoded data (NRRD byte skip, NIfTI
 *      vox_offset); or, when skip_to_end is set (byte skip -1, HeaderSize
 *      -1, raw encoding only), the samples are the file's last bytes;
 *   5. the samples, desc.dims and desc.type, in desc.endian order, which
 *      must end exactly where the decoded data ends.
 * Values are stored * scale + shift (NIfTI scl_slope, scl_inter; 1 and 0
 * elsewhere); transfer functions see the scaled values.
 */
typedef struct header_info {
    sw_file_format format;
    sw_volume_desc desc; /* dims, type, endian, spacing; offset 0    */
    sw_encoding encoding;
    char data_file[SW_MAX_DATA_NAME]; /* as written; "" = same file      */
    int nifti_pair;                   /* NIfTI-1 "ni1": the samples are in the .img
                                         beside the .hdr, which sw_volume_open
                                         names in data_file (.img or .img.gz)   */
    uint64_t data_start;
    uint64_t line_skip;
    uint64_t byte_skip;
    int skip_to_end;
    double scale, shift; /* finite; scale != 0                       */
    /* the header field desc.world_from_index came from, for sw_file_info
       ("" when desc.oriented is 0) */
    char orientation_source[64];
    /* A 4-D file is a series of volumes along its last axis, each laid
       out as a 3-D file's samples, one after the other: volumes of them
       (1 for a 3-D file), and that axis in words ("dim[4], step 2 s",
       "axis 3, kind list"; "" for a 3-D file). */
    uint32_t volumes;
    char series_axis[64];
} header_info;

/*
 * Pure header parsers: text (or bytes) in, description out; no file is
 * touched, so they may be given any bytes (they are fuzzed). buf need not
 * be NUL-terminated; a NUL byte inside a text header is an error. On
 * failure out is untouched, the status is SW_ERR_FORMAT (malformed),
 * SW_ERR_UNSUPPORTED (valid but not handled: other encodings, list data
 * files, other dimensions) or SW_ERR_LIMIT, with the detail in the
 * context. Dims are checked against SW_MAX_DIM but not against a voxel
 * limit (sw_volume_open does that).
 *
 * NRRD: buf starts with "NRRD000N"; the header ends at the first empty
 * line (data_start is the byte after it) or at the end of buf, which is
 * an error unless a data file is named.
 */
sw_status nrrd_parse_header(sw_context *ctx, const char *buf, size_t len, header_info *out);
/* MetaImage "Key = Value" lines; ElementDataFile is the last one, and
   with LOCAL the samples start on the next line (data_start). */
sw_status metaimage_parse_header(sw_context *ctx, const char *buf, size_t len,
                                 header_info *out);
/* The first 348 bytes of a NIfTI-1 single file ("n+1") or of the header
   of a .hdr/.img pair ("ni1": nifti_pair set, byte_skip the offset into
   the .img), either byte order; len >= 348. encoding is raw; the caller
   knows about gzip and where a pair's samples are. */
sw_status nifti_parse_header(sw_context *ctx, const void *buf, size_t len, header_info *out);
/* A file name (a folder part is ignored) in the form NAME_WxHxD_TYPE.raw,
   TYPE one of sw_scalar_name's; fills dims and type of out, which is
   otherwise left as it was. SW_ERR_FORMAT if the name does not fit. */
sw_status rawname_parse(sw_context *ctx, const char *path, sw_volume_desc *out);

/* The formats not read (DICOM, MGH/MGZ, MINC, VTK), told by the first
   len bytes of the file (inflated when it is gzipped) or by its name:
   SW_ERR_UNSUPPORTED naming the format and a converter, or SW_OK (and
   nothing recorded) when the file is none of them. */
sw_status foreign_check(sw_context *ctx, const char *path, const uint8_t *head, size_t len);

/* What the parsers share. */

/* Defaults: unknown format, uint8 little endian, spacing 1, raw encoding,
   samples in the same file from byte 0, scale 1, shift 0, one volume. */
void header_info_init(header_info *info, sw_file_format format);

/* Copy a data file name into info->data_file; fails (recording why) on
   an empty or too long name or one with a NUL byte. */
sw_status header_set_data_file(sw_context *ctx, const char *what, lex_span name,
                               header_info *info);

/* Refuse a text header that holds a NUL byte (before any parsing, so that
   no string function can be fooled by one). */
sw_status header_check_text(sw_context *ctx, const char *what, const char *buf, size_t len);

#endif /* SW_HEADER_H */
