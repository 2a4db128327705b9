/*
 * example.c - the smallest complete use of libshearwarp: render the
 * built-in demo volume to a PNG, checking every status.
 *
 *     example [OUT.png]      (default example.png)
 */
#include <stdio.h>
#include <stdlib.h>

#include "shearwarp.h"

#define SIZE 512

int main(int argc, char **argv)
{
    const char *out = argc > 1 ? argv[1] : "example.png";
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
    sw_renderer_options_init(&made_for);
    sw_render_options_init(&frame);
    frame.warp_filter = SW_WARP_CUBIC;
    sw_view_init(&view);
    view.azimuth = 30;
    view.elevation = 20;
    if ((st = sw_volume_create_demo(ctx, 128, &vol)) == SW_OK &&
        (st = sw_transfer_create(ctx, &tf)) == SW_OK && (st = sw_transfer_demo(tf)) == SW_OK &&
        (st = sw_renderer_create(ctx, vol, tf, &made_for, &r)) == SW_OK &&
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
