/*
 * volfiles.h - making small volume files for the format suites
 * (test_formats, test_bad_files): VF_NX x VF_NY x VF_NZ samples whose
 * values are known, headers around them, gzip, and the check that a file
 * opens to the same samples as its raw equivalent.
 */
#ifndef SW_VOLFILES_H
#define SW_VOLFILES_H

#include <stddef.h>
#include <stdint.h>

#include "shearwarp.h"

#define VF_NX 4
#define VF_NY 3
#define VF_NZ 2
#define VF_NV (VF_NX * VF_NY * VF_NZ)

/* The spellings of the eight scalar types, in sw_scalar_type order. */
extern const char *const vf_nrrd_type[];
extern const char *const vf_meta_type[];
extern const int vf_nifti_code[];

/* A value of type t for voxel i, exactly representable in t. */
double vf_value_of(sw_scalar_type t, size_t i);
/* VF_NV samples of type t in byte order e at dst; returns their bytes. */
size_t vf_put_samples(uint8_t *dst, sw_scalar_type t, sw_endian e);
/* Compress with a gzip (gzip = 1) or zlib wrapper; malloc'ed. */
uint8_t *vf_pack(const void *data, size_t len, int gzip, size_t *out_len);
/* Text followed by bytes, into dir/name; returns the path (static). */
const char *vf_write_parts(const char *dir, const char *name, const char *text,
                           const void *data, size_t len);
/* Every sample equals the raw equivalent (vf_value_of * scale + shift). */
void vf_check_samples(const sw_volume *v, sw_scalar_type t, double scale, double shift);
/* Open with default options and compare with the raw file of the same
   samples loaded by sw_volume_load: the raw loader is the reference. */
void vf_check_open(const char *dir, const char *path, sw_scalar_type t, sw_file_format format);
/* A NIfTI-1 header of 352 bytes for the samples of code, in byte order
   e; returns its size. */
size_t vf_nifti_header(uint8_t *h, int code, size_t bits, sw_endian e, float slope,
                       float inter);
/* n bytes of the host value at src, into dst in byte order e. */
void vf_put_swapped(uint8_t *dst, const void *src, size_t n, sw_endian e);

#endif /* SW_VOLFILES_H */
