/*
 * gzip.h - inflating gzip and zlib streams (NRRD gzip encoding, NIfTI
 * .nii.gz, MetaImage CompressedData) into exactly the bytes a header
 * describes. Internal.
 */
#ifndef SW_GZIP_H
#define SW_GZIP_H

#include <stdio.h>

#include "context.h"

/* The most a deflate stream can expand (each 258-byte match costs at
   least 2 bits: 258 * 8 / 2 = 1032), plus room for a small stream's
   headers. A compressed part smaller than need / GZIP_MAX_RATIO cannot
   hold the samples, which is known before anything is allocated. */
#define GZIP_MAX_RATIO 1032u
#define GZIP_SLACK 1024u

/*
 * Inflate the stream that starts at f's position: discard skip bytes,
 * then fill dst with exactly bytes bytes. The stream (and any further
 * gzip members, and the file) must end right there: a stream that ends
 * early, holds more, is corrupt or is followed by other bytes is an error
 * naming path. Buffers and zlib's state go through the context's
 * allocator (libdeflate's state does not: gzip.c says why).
 */
sw_status gzip_read_exact(sw_context *ctx, FILE *f, const char *path, uint64_t skip,
                          uint8_t *dst, size_t bytes);

/* gzip_read_exact into the buffer *samples (bytes bytes, from the
   context), which a byte skip may replace by a larger one of the
   context's holding the samples at its start (the old one freed): the
   samples are then moved down within the buffer they were inflated
   into instead of copied into fresh memory, which must first be
   faulted in. */
sw_status gzip_read_samples(sw_context *ctx, FILE *f, const char *path, uint64_t skip,
                            void **samples, size_t bytes);

/* gzip_read_exact by each inflater, for the tests that compare them.
   The stream (zlib): any skip, and the exact diagnosis of a bad stream.
   The whole buffer (libdeflate): *declined set, and f where it was, when
   it cannot read or inflate the rest of f into exactly dst (a bad
   stream, a file too large for bytes, no memory); then nothing is
   known about dst. */
sw_status gzip_read_exact_zlib(sw_context *ctx, FILE *f, const char *path, uint64_t skip,
                               uint8_t *dst, size_t bytes);
sw_status gzip_read_exact_whole(sw_context *ctx, FILE *f, const char *path, uint64_t skip,
                                uint8_t *dst, size_t bytes, int *declined);

/* One volume of a series: as gzip_read_exact, but the stream holds after
   more bytes past dst's (the later volumes), which are not inflated, so
   the stream's end is checked only when after is 0: reading volume k
   costs inflating volumes 0..k. */
sw_status gzip_read_within(sw_context *ctx, FILE *f, const char *path, uint64_t skip,
                           uint8_t *dst, size_t bytes, uint64_t after);

/* A stream kept open between reads, for the volumes of a series one
   after another: each read inflates from where the last ended, so that
   reading every volume in order inflates the file once. f (owned by the
   stream from then on, closed by gzip_stream_close) is positioned at the
   stream's first byte, start. */
typedef struct gzip_stream gzip_stream;
sw_status gzip_stream_open(sw_context *ctx, FILE *f, const char *path, uint64_t start,
                           gzip_stream **out);
/* As gzip_read_within, skip counted from the stream's start; a skip
   before the end of the last read starts the stream over. After a failure
   the next read starts over too. */
sw_status gzip_stream_read(gzip_stream *s, uint64_t skip, uint8_t *dst, size_t bytes,
                           uint64_t after);
void gzip_stream_close(gzip_stream *s);

/* The first max bytes (fewer if the stream is shorter) of the stream at
   f's position; *got says how many. For reading a header. */
sw_status gzip_read_prefix(sw_context *ctx, FILE *f, const char *path, uint8_t *dst, size_t max,
                           size_t *got);

#endif /* SW_GZIP_H */
