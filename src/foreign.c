/*
 * foreign.c - the volume formats shearwarp does not read, told by their
 * first bytes or their name, so that a user who gives one learns what it
 * is and which tool converts it, instead of hearing that its name does
 * not end in .raw. Pure, like the header parsers: bytes in, a verdict out.
 *
 * The marks looked for (the gzip layer of .mgz and .nii.gz already
 * inflated by the caller):
 *
 *     DICOM       "DICM" at byte 128, after the 128-byte preamble (PS3.10
 *                 7.1); a file without the preamble (older ACR-NEMA) is
 *                 known by its name only (.dcm, .ima)
 *     MGH / MGZ   FreeSurfer: int32 version 1, big endian, then width,
 *                 height, depth, frames (int32 >= 1) and type (int32 0
 *                 uchar, 1 int, 3 float, 4 short); .mgz is it gzipped
 *     MINC 1      netCDF classic: "CDF\x01", or "CDF\x02" (64-bit offsets)
 *     MINC 2      HDF5: "\x89HDF\r\n\x1a\n"
 *     VTK         legacy: "# vtk DataFile Version"; XML: "<VTKFile"
 *                 within the first bytes
 *     Analyze 7.5 sizeof_hdr 348 in either byte order, no NIfTI magic:
 *                 only in a .hdr, which the NIfTI reader already refuses
 *                 with its own words, so not here
 */
#include "header.h"

#include <string.h>

/* The name's last characters, compared without case. */
static int name_ends(const char *path, const char *tail)
{
    size_t n = strlen(path), m = strlen(tail), i;
    if (n < m)
        return 0;
    for (i = 0; i < m; i++) {
        char c = path[n - m + i];
        if (c >= 'A' && c <= 'Z')
            c = (char)(c - 'A' + 'a');
        if (c != tail[i])
            return 0;
    }
    return 1;
}

static uint32_t be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | (uint32_t)p[3];
}

/* An MGH header's first 28 bytes as FreeSurfer writes them: version 1,
   four sizes in range, a known type. Six words must all fit, which raw
   samples seldom do. */
static int looks_mgh(const uint8_t *b, size_t len)
{
    uint32_t i, type;
    if (len < 28 || be32(b) != 1)
        return 0;
    for (i = 1; i <= 4; i++) {
        uint32_t d = be32(b + 4 * i);
        if (d < 1 || d > SW_MAX_DIM)
            return 0;
    }
    type = be32(b + 20);
    return type == 0 || type == 1 || type == 3 || type == 4;
}

static int contains(const uint8_t *b, size_t len, const char *s)
{
    size_t m = strlen(s), i;
    for (i = 0; i + m <= len; i++)
        if (memcmp(b + i, s, m) == 0)
            return 1;
    return 0;
}

#define NIBABEL_SAVE                                                                           \
    "python3 -c \"import nibabel as n, sys; n.save(n.load(sys.argv[1]), sys.argv[2])\" IN "    \
    "OUT.nii.gz"

sw_status foreign_check(sw_context *ctx, const char *path, const uint8_t *head, size_t len)
{
    if ((len >= 132 && memcmp(head + 128, "DICM", 4) == 0) || name_ends(path, ".dcm") ||
        name_ends(path, ".ima"))
        return ctx_fail(ctx, SW_ERR_UNSUPPORTED,
                        "%s is a DICOM file, which shearwarp does not read; convert the "
                        "series' folder to NIfTI with 'dcm2niix -z y -o OUTDIR FOLDER' "
                        "(Debian package dcm2niix)",
                        path);
    if (looks_mgh(head, len) || name_ends(path, ".mgz") || name_ends(path, ".mgh"))
        return ctx_fail(ctx, SW_ERR_UNSUPPORTED,
                        "%s is a FreeSurfer MGH%s volume, which shearwarp does not read; "
                        "convert it with 'mri_convert IN OUT.nii.gz' (FreeSurfer) or "
                        "nibabel: " NIBABEL_SAVE,
                        path, name_ends(path, ".mgz") ? "/MGZ" : "");
    if (len >= 4 && memcmp(head, "CDF", 3) == 0 && (head[3] == 1 || head[3] == 2))
        return ctx_fail(ctx, SW_ERR_UNSUPPORTED,
                        "%s is a netCDF file (MINC 1), which shearwarp does not read; "
                        "convert it with 'mnc2nii IN OUT.nii' (minc-tools) or nibabel: "
                        "" NIBABEL_SAVE,
                        path);
    if (len >= 8 && memcmp(head, "\x89HDF\r\n\x1a\n", 8) == 0)
        return ctx_fail(ctx, SW_ERR_UNSUPPORTED,
                        "%s is an HDF5 file%s, which shearwarp does not read; for MINC 2 "
                        "convert it with 'mnc2nii IN OUT.nii' (minc-tools) or nibabel "
                        "(with h5py): " NIBABEL_SAVE,
                        path, name_ends(path, ".mnc") ? " (MINC 2)" : "");
    if (name_ends(path, ".mnc") || name_ends(path, ".mnc.gz"))
        return ctx_fail(ctx, SW_ERR_UNSUPPORTED,
                        "%s is named as a MINC file, which shearwarp does not read; convert "
                        "it with 'mnc2nii IN OUT.nii' (minc-tools)",
                        path);
    if ((len >= 14 && memcmp(head, "# vtk DataFile", 14) == 0) ||
        contains(head, len, "<VTKFile") || name_ends(path, ".vtk") || name_ends(path, ".vti"))
        return ctx_fail(ctx, SW_ERR_UNSUPPORTED,
                        "%s is a VTK file, which shearwarp does not read; save it as "
                        "MetaImage (.mhd) or NRRD, with ParaView (File > Save Data), 3D "
                        "Slicer, or VTK's vtkMetaImageWriter",
                        path);
    return SW_OK;
}
