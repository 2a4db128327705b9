/*
 * orient.h - patient space: a volume's index-to-world matrix (RAS,
 * millimetres; sw_volume_desc), its checks and its orientation code.
 * Internal; the codes' two public functions are in shearwarp.h.
 */
#ifndef SW_ORIENT_H
#define SW_ORIENT_H

#include "context.h"

/* Check an oriented description's matrix: finite, and its columns long
   enough and independent enough to invert. SW_OK for an unoriented one;
   else SW_ERR_INVALID naming the volume. */
sw_status orient_check(sw_context *ctx, const sw_volume_desc *d, const char *name);

/* The length of index axis i's column: the voxel's size along it. */
double orient_column_length(const double world_from_index[3][4], unsigned i);

/* An oriented description's spacing, from its columns. */
void orient_take_spacing(sw_volume_desc *d);

/* Point index axis i along directions[i] (unit vectors), keeping the
   voxel's sizes (the spacing, or the columns' lengths when oriented) and
   the origin (world_from_index's last column; 0 when not oriented). */
void orient_set_directions(sw_volume_desc *d, const double directions[3][3]);

/* The matrix of spacing, unit directions and origin: column i is
   directions[i] * spacing[i], the last column origin. */
void orient_compose(const double directions[3][3], const double spacing[3],
                    const double origin[3], double world_from_index[3][4]);

/*
 * The volume in RAS storage order: index axis x along the world's R (or
 * nearest it), y along A, z along S, each increasing that way. Stored any
 * other way (LAS, LPS, ITK's LSA...), the same grid of voxels is copied
 * into that order, which moves samples and rounds nothing; the matrix
 * follows, so every voxel keeps its place in the world. Copies of one
 * grid in different storage orders then classify, encode and render to
 * the same bits, and none is mirrored. *out is NULL when vol is in that
 * order already or has no orientation.
 */
sw_status orient_canonical(sw_context *ctx, const sw_volume *vol, sw_volume **out);

/* How orient_canonical reorders d: the copy's axis w is d's axis src[w],
   counted from the other end (voxel n - 1 - q) where flip[w]. Returns 1
   when it reorders, else 0 with the identity in src and flip. */
int orient_canonical_map(const sw_volume_desc *d, unsigned src[3], int flip[3]);

#endif /* SW_ORIENT_H */
