/*
 * test_bom.c - a UTF-8 byte-order mark before a text file, as some
 * editors write one: the formats this project owns (transfer functions,
 * label tables) and hand-edited MetaImage headers read the file as if it
 * were not there; NRRD, whose specification has the file start with its
 * magic, refuses it and says why.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "header.h"
#include "testctx.h"

#define BOM "\xef\xbb\xbf"

static void test_transfer_function(void **state)
{
    static const char plain[] = "opacity 0 0\nopacity 100 1\ncolor 50 1 0 0\n";
    static const char marked[] = BOM "opacity 0 0\nopacity 100 1\ncolor 50 1 0 0\n";
    sw_transfer *a, *b;
    int v;
    (void)state;
    assert_int_equal(sw_transfer_create(ctx, &a), SW_OK);
    assert_int_equal(sw_transfer_create(ctx, &b), SW_OK);
    assert_int_equal(sw_transfer_parse(a, plain, strlen(plain), "plain.tf"), SW_OK);
    assert_int_equal(sw_transfer_parse(b, marked, strlen(marked), "marked.tf"), SW_OK);
    for (v = -10; v <= 110; v += 3) {
        double ra[4], rb[4];
        sw_transfer_eval(a, v, ra);
        sw_transfer_eval(b, v, rb);
        assert_memory_equal(ra, rb, sizeof(ra));
    }
    /* only at the start: a mark inside is an unknown rule */
    assert_int_equal(sw_transfer_parse(b, "opacity 0 0\n" BOM "opacity 1 1\n", 27, "x.tf"),
                     SW_ERR_FORMAT);
    sw_transfer_destroy(a);
    sw_transfer_destroy(b);
}

static void test_label_table(void **state)
{
    static const char marked[] = BOM "1 cortex 255 0 0 255\n2 white 0 255 0 128\n";
    sw_labels *t;
    (void)state;
    assert_int_equal(sw_labels_parse(ctx, marked, strlen(marked), "marked.lut", &t), SW_OK);
    assert_int_equal(sw_labels_count(t), 2);
    assert_int_equal(sw_labels_at(t, 0)->index, 1);
    assert_string_equal(sw_labels_at(t, 0)->name, "cortex");
    sw_labels_destroy(t);
}

static void test_metaimage_header(void **state)
{
    static const char marked[] = BOM "ObjectType = Image\nNDims = 3\nDimSize = 2 3 4\n"
                                     "ElementType = MET_UCHAR\nElementDataFile = x.raw\n";
    header_info h;
    (void)state;
    assert_int_equal(metaimage_parse_header(ctx, marked, strlen(marked), &h), SW_OK);
    assert_int_equal(h.desc.dims[0], 2);
    assert_int_equal(h.desc.dims[2], 4);
    assert_string_equal(h.data_file, "x.raw");
}

static void test_nrrd_header_refuses_it(void **state)
{
    static const char marked[] = BOM "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 3 4\n"
                                     "encoding: raw\ndata file: x.raw\n\n";
    header_info h;
    (void)state;
    assert_int_equal(nrrd_parse_header(ctx, marked, strlen(marked), &h), SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "byte-order mark"));
    assert_int_equal(nrrd_parse_header(ctx, marked + 3, strlen(marked) - 3, &h), SW_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_transfer_function),
        cmocka_unit_test(test_label_table),
        cmocka_unit_test(test_metaimage_header),
        cmocka_unit_test(test_nrrd_header_refuses_it),
    };
    return cmocka_run_group_tests(tests, tu_context_setup, tu_context_teardown);
}
