/*
 * view.h - a view's rotation: the named views of patient space, the
 * angles turned from them, the world-space form. Internal; the public
 * functions are in shearwarp.h.
 */
#ifndef SW_VIEW_H
#define SW_VIEW_H

#include "context.h"

/* out = a b, 3x3. Products with zero entries of b are left out, so a
   signed permutation b moves a's entries without rounding them (or
   changing the sign of a zero), and the index-space camera's matrices
   come out as they did when it was the only one. */
void view_mat3_mul(const double a[3][3], const double b[3][3], double out[3][3]);

/* sw_view_rotation without the argument checks. */
void view_eye_from_world(const sw_view *view, int oriented, double eye_from_world[3][3]);

/* A view's fields checked: finite angles or a rotation that is one,
   zoom > 0, a known `from`. SW_ERR_INVALID with the reason otherwise. */
sw_status view_check(sw_context *ctx, const sw_view *view);

#endif /* SW_VIEW_H */
