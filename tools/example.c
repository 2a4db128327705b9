/*
 * example.c - the smallest complete use of libshearwarp: render a volume
 * to a PNG from a named side of the patient, or from a camera placed in
 * the world, checking every status.
 *
 *     example [OUT.png [VIEW [INPUT]]]
 *
 * OUT.png defaults to example.png. VIEW is anterior (the default),
 * posterior, left, right, superior or inferior, or "oblique": a camera
 * set up in world space by sw_view_look_at, in front, to the patient's
 * left and above. INPUT is a NIfTI-1, NRRD or MetaImage file, whose
 * header places it in the patient (RAS millimetres); without one, the
 * built-in demo volume, which has no orientation: its x, y and z axes
 * then stand for right, anterior and superior.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shearwarp.h"

#define SIZE 512

int main(int argc, char **argv)
{
    const char *out = argc > 1 ? argv[1] : "example.png";
    const char *side = argc > 2 ? argv[2] : "anterior";
    const char *input = argc > 3 ? argv[3] : NULL;
    sw_context *ctx = NULL;
    sw_volume *vol = NULL;
    sw_transfer *tf = NULL;
    sw_renderer *r = NULL;
    sw_renderer_options made_for; /* fixed for the renderer's life */
    sw_render_options frame;      /* may change between frames     */
    sw_view view;
    uint8_t *rgba = malloc(SIZE * SIZE * 4);
    sw_status st;

    if (rgba == NULL || (st = sw_context_create(NULL, &ctx)) != SW_OK) {
        fprintf(stderr, "example: cannot start\n");
        return 70;
    }
    sw_view_init(&view);
    if (strcmp(side, "oblique") == 0) {
        /* world coordinates: only the direction from `at` to `from`
           matters in a parallel projection */
        const double from[3] = {-1, 2, 1}, at[3] = {0, 0, 0}, up[3] = {0, 0, 1};
        st = sw_view_look_at(&view, from, at, up);
    } else {
        st = sw_view_parse(side, &view.from);
    }
    if (st != SW_OK) {
        fprintf(stderr, "example: unknown view '%s'\n", side);
        sw_context_destroy(ctx);
        free(rgba);
        return 64;
    }
    sw_renderer_options_init(&made_for);
    sw_render_options_init(&frame);
    frame.warp_filter = SW_WARP_CUBIC;
    if (input != NULL)
        st = sw_volume_open(ctx, input, NULL, &vol, NULL);
    else
        st = sw_volume_create_demo(ctx, 128, &vol);
    if (st == SW_OK && (st = sw_transfer_create(ctx, &tf)) == SW_OK) {
        double lo, hi;
        sw_volume_range(vol, &lo, &hi);
        /* a file's grey ramp over the middle half of its values */
        st = input != NULL ? sw_transfer_ramp(tf, lo + (hi - lo) / 4, hi - (hi - lo) / 4, 0.5)
                           : sw_transfer_demo(tf);
    }
    if (st == SW_OK && (st = sw_renderer_create(ctx, vol, tf, &made_for, &r)) == SW_OK &&
        (st = sw_renderer_set_options(r, &frame)) == SW_OK &&
        (st = sw_render(r, &view, SIZE, SIZE, rgba, SIZE * 4)) == SW_OK)
        st = sw_write_png(ctx, out, rgba, SIZE, SIZE, SIZE * 4, 0);
    if (st != SW_OK)
        fprintf(stderr, "example: %s\n", sw_context_error(ctx));
    else
        printf("wrote %s\n", out);
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
    sw_context_destroy(ctx);
    free(rgba);
    return st == SW_OK ? 0 : 1;
}
