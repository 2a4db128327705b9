/*
 * test_labels.c - label tables in 3D Slicer's colour-table format,
 * FreeSurfer's FreeSurferColorLUT.txt and ITK-SNAP's label description
 * files. Debian ships neither FreeSurfer nor ITK-SNAP, so their tables
 * here follow the formats' documentation (see each).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static const char slicer[] = "# Color table file GenericColors.txt\n"
                             "# 4 values\n"
                             "0 Background 0 0 0 0\n"
                             "\n"
                             "17 Left-Hippocampus 220 216 20 255   # a comment\r\n"
                             "\t2 bone 241 214 145 255\n"
                             "1000 ctx-lh-unknown 25 5 25 0";

static void test_parse(void **state)
{
    sw_context *ctx;
    sw_labels *t = NULL;
    const sw_label *l;
    (void)state;
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    if (sw_labels_parse(ctx, slicer, strlen(slicer), "generic.txt", &t) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    assert_int_equal(sw_labels_count(t), 4);
    /* in index order */
    assert_int_equal(sw_labels_at(t, 0)->index, 0);
    assert_int_equal(sw_labels_at(t, 1)->index, 2);
    assert_int_equal(sw_labels_at(t, 2)->index, 17);
    assert_int_equal(sw_labels_at(t, 3)->index, 1000);
    assert_null(sw_labels_at(t, 4));
    l = sw_labels_find(t, 17);
    assert_non_null(l);
    assert_string_equal(l->name, "Left-Hippocampus");
    assert_int_equal(l->rgba[0], 220);
    assert_int_equal(l->rgba[3], 255);
    l = sw_labels_find(t, 1000);
    assert_non_null(l);
    assert_int_equal(l->rgba[3], 0); /* hidden */
    assert_null(sw_labels_find(t, 3));
    assert_null(sw_labels_find(t, 5000));
    sw_labels_destroy(t);
    sw_labels_destroy(NULL);
    /* an empty table is fine */
    assert_int_equal(sw_labels_parse(ctx, "# nothing\n", 10, "e", &t), SW_OK);
    assert_int_equal(sw_labels_count(t), 0);
    assert_null(sw_labels_find(t, 0));
    sw_labels_destroy(t);
    sw_context_destroy(ctx);
}

static void test_errors(void **state)
{
    static const struct {
        const char *text, *msg;
        sw_status st;
    } bad[] = {
        {"1 a 1 2 3\n", "lut:1: expected INDEX NAME R G B A", SW_ERR_FORMAT},
        {"1 a 1 2 3 4 5\n", "lut:1: expected", SW_ERR_FORMAT},
        {"# x\n-1 a 1 2 3 4\n", "lut:2: index '-1'", SW_ERR_FORMAT},
        {"+1 a 1 2 3 4\n", "index '+1'", SW_ERR_FORMAT},
        {"2147483648 a 1 2 3 4\n", "index '2147483648'", SW_ERR_FORMAT},
        {"1 a 256 2 3 4\n", "R '256' is not a whole number 0..255", SW_ERR_FORMAT},
        {"1 a 1 2 3 0.5\n", "A '0.5'", SW_ERR_FORMAT},
        {"1 a 1 2 -3 4\n", "B '-3'", SW_ERR_FORMAT},
        {"1 a 1 2 3 4\n1 b 1 2 3 4\n", "lut:2: index 1 appears twice, first on line 1",
         SW_ERR_FORMAT},
        /* both lines, comments and blanks counted, whatever the order */
        {"5 a 1 2 3 4\n# c\n\n2 b 1 2 3 4\n5 c 1 2 3 4\n",
         "lut:5: index 5 appears twice, first on line 1", SW_ERR_FORMAT},
        {"9 a 1 2 3 4\n2 b 1 2 3 4\n9 c 1 2 3 4\n2 d 1 2 3 4\n",
         "lut:4: index 2 appears twice, first on line 2", SW_ERR_FORMAT},
        {"1 aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa"
         "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa 1 2 3 4\n",
         "longer than 127 bytes", SW_ERR_LIMIT},
    };
    sw_context *ctx;
    sw_labels *t;
    size_t i;
    (void)state;
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        sw_status st;
        t = NULL;
        st = sw_labels_parse(ctx, bad[i].text, strlen(bad[i].text), "lut", &t);
        if (st != bad[i].st || strstr(sw_context_error(ctx), bad[i].msg) == NULL)
            fail_msg("case %zu: status %d, \"%s\" (want \"%s\")", i, st, sw_context_error(ctx),
                     bad[i].msg);
        assert_null(t);
    }
    /* a NUL byte, and text that does not end in NUL */
    t = NULL;
    assert_int_equal(sw_labels_parse(ctx, "1 a 1 2 3 4\n2 b\0 1 2 3 4\n", 24, "lut", &t),
                     SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "lut:2: NUL"));
    assert_int_equal(sw_labels_parse(ctx, "1 a 1 2 3 4XXXX", 11, "lut", &t), SW_OK);
    assert_int_equal(sw_labels_at(t, 0)->rgba[3], 4);
    sw_labels_destroy(t);
    sw_context_destroy(ctx);
}

static void test_load_and_allocation_failures(void **state)
{
    const char *dir = tu_tmpdir();
    const char *path = tu_path(dir, "lut.txt");
    sw_context *ctx;
    sw_labels *t = NULL;
    long k;
    (void)state;
    assert_int_equal(tu_write_file(path, slicer, strlen(slicer)), 0);
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    assert_int_equal(sw_labels_load(ctx, path, &t), SW_OK);
    assert_int_equal(sw_labels_count(t), 4);
    sw_labels_destroy(t);
    assert_int_equal(sw_labels_load(ctx, tu_path(dir, "none.txt"), &t), SW_ERR_OPEN);
    assert_non_null(strstr(sw_context_error(ctx), "none.txt"));
    sw_context_destroy(ctx);
    for (k = 2; k < 10; k++) {
        tu_counter c;
        sw_allocator a;
        sw_status st;
        memset(&c, 0, sizeof(c));
        c.fail_at = k;
        a = tu_counting_allocator(&c);
        assert_int_equal(sw_context_create(&a, &ctx), SW_OK);
        t = NULL;
        st = sw_labels_load(ctx, tu_path(dir, "lut.txt"), &t);
        assert_true(st == SW_OK || st == SW_ERR_NOMEM);
        sw_labels_destroy(t);
        sw_context_destroy(ctx);
        assert_int_equal(c.allocs, c.releases);
        if (st == SW_OK)
            break;
    }
    tu_rmtree(dir);
}

/* The FreeSurfer wiki's LabelsClutsAnnotationFiles page: its example
   lines, and FreeSurferColorLUT.txt's seventh column (tissue type) that
   CTABreadASCII reads when present. A is a transparency there. */
static const char freesurfer[] =
    "#$Id: FreeSurferColorLUT.txt,v 1.38.2.1 2007/08/20 01:52:07 nicks Exp $\n"
    "#No. Label Name:                            R   G   B   A\n"
    "\n"
    "0   Unknown                                 0   0   0   0\n"
    "1   Left-Cerebral-Exterior                  70  130 180 0\n"
    "2   Left-Cerebral-White-Matter              245 245 245 0\n"
    "3   Left-Cerebral-Cortex                    205 62  78  0\n"
    "17  Left-Hippocampus                        220 216 20  0   1\n"
    "77  WM-hypointensities                      200 70  255 55\n";

/* ITK-SNAP's label description file, as its header comment (written by
   ITK-SNAP into every such file) documents it. */
static const char itksnap[] = "################################################\n"
                              "# ITK-SnAP Label Description File\n"
                              "# File format: \n"
                              "# IDX   -R-  -G-  -B-  -A--  VIS MSH  LABEL\n"
                              "# Fields: \n"
                              "#    IDX:   Zero-based index \n"
                              "#    -R-:   Red color component (0..255)\n"
                              "#    -G-:   Green color component (0..255)\n"
                              "#    -B-:   Blue color component (0..255)\n"
                              "#    -A-:   Label transparency (0.00 .. 1.00)\n"
                              "#    VIS:   Label visibility (0 or 1)\n"
                              "#    IDX:   Label mesh visibility (0 or 1)\n"
                              "#  LABEL:   Label description \n"
                              "################################################\n"
                              "    0     0    0    0        0  0  0    \"Clear Label\"\n"
                              "    1   255    0    0        1  1  1    \"Label 1\"\n"
                              "    2     0  255    0      0.5  1  1    \"left # hippocampus\"\n"
                              "    3     0    0  255        1  0  1    \"hidden\"  \r\n";

static void test_freesurfer(void **state)
{
    sw_context *ctx;
    sw_labels *t = NULL;
    const sw_label *l;
    (void)state;
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    if (sw_labels_parse(ctx, freesurfer, strlen(freesurfer), "FreeSurferColorLUT.txt", &t) !=
        SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    assert_int_equal(sw_labels_count(t), 6);
    l = sw_labels_find(t, 2);
    assert_string_equal(l->name, "Left-Cerebral-White-Matter");
    assert_int_equal(l->rgba[0], 245);
    assert_int_equal(l->rgba[3], 255); /* 255 - 0: opaque */
    assert_int_equal(sw_labels_find(t, 77)->rgba[3], 200);
    assert_int_equal(sw_labels_find(t, 17)->rgba[3], 255);
    assert_int_equal(sw_labels_find(t, 0)->rgba[3], 0); /* Unknown is never drawn */
    sw_labels_destroy(t);
    /* no heading, but every A 0: FreeSurfer's, not a table hiding all */
    assert_int_equal(sw_labels_parse(ctx, "0 Unknown 0 0 0 0\n4 x 1 2 3 0\n", 29, "lut", &t),
                     SW_OK);
    assert_int_equal(sw_labels_find(t, 4)->rgba[3], 255);
    sw_labels_destroy(t);
    /* a seventh column only in FreeSurfer's tables, and a whole number */
    t = NULL;
    assert_int_equal(sw_labels_parse(ctx, "# FreeSurfer\n1 a 1 2 3 0 x\n", 27, "fs", &t),
                     SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "fs:2: tissue type 'x'"));
    assert_int_equal(sw_labels_parse(ctx, "# FreeSurfer\n1 a 1 2 3 0 1 2\n", 29, "fs", &t),
                     SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "fs:2: expected INDEX NAME R G B A [TISSUE"));
    assert_null(t);
    sw_context_destroy(ctx);
}

static void test_itksnap(void **state)
{
    static const struct {
        const char *text, *msg;
    } bad[] = {
        {"1 255 0 0 1 1 1 label\n", "snap:2: expected IDX R G B A VIS MSH \"LABEL\""},
        {"1 255 0 0 1 1 \"a\"\n", "snap:2: expected IDX"},
        {"1 255 0 0 1 1 1 \"a\" b\n", "snap:2: expected IDX"},
        {"1 255 0 0 1 1 1 \"a\n", "snap:2: expected IDX"},
        {"1 256 0 0 1 1 1 \"a\"\n", "snap:2: R '256' is not a whole number 0..255"},
        {"1 255 0 0 1.5 1 1 \"a\"\n", "snap:2: A '1.5' is not a number 0..1"},
        {"1 255 0 0 1 2 1 \"a\"\n", "snap:2: VIS '2' is not a whole number 0..1"},
        {"1 255 0 0 1 1 1 \"\"\n", "snap:2: the label's name is empty"},
    };
    sw_context *ctx;
    sw_labels *t = NULL;
    const sw_label *l;
    size_t i;
    (void)state;
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    if (sw_labels_parse(ctx, itksnap, strlen(itksnap), "snap.txt", &t) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    assert_int_equal(sw_labels_count(t), 4);
    l = sw_labels_find(t, 0);
    assert_string_equal(l->name, "Clear Label");
    assert_int_equal(l->rgba[3], 0);
    l = sw_labels_find(t, 1);
    assert_string_equal(l->name, "Label 1");
    assert_int_equal(l->rgba[0], 255);
    assert_int_equal(l->rgba[3], 255);
    l = sw_labels_find(t, 2);
    assert_string_equal(l->name, "left # hippocampus"); /* '#' inside the quotes */
    assert_int_equal(l->rgba[3], 128);                  /* round(255 * 0.5) */
    l = sw_labels_find(t, 3);
    assert_int_equal(l->rgba[2], 255);
    assert_int_equal(l->rgba[3], 0); /* VIS 0 */
    sw_labels_destroy(t);
    for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        /* ITK-SNAP's by its heading, whatever the line holds */
        char text[256];
        snprintf(text, sizeof(text), "# ITK-SnAP Label Description File\n%s", bad[i].text);
        t = NULL;
        if (sw_labels_parse(ctx, text, strlen(text), "snap", &t) != SW_ERR_FORMAT ||
            strstr(sw_context_error(ctx), bad[i].msg) == NULL)
            fail_msg("case %zu: \"%s\" (want \"%s\")", i, sw_context_error(ctx), bad[i].msg);
        assert_null(t);
    }
    sw_context_destroy(ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_load_and_allocation_failures),
        cmocka_unit_test(test_freesurfer),
        cmocka_unit_test(test_itksnap),
    };
    return cmocka_run_group_tests_name("labels", tests, NULL, NULL);
}
