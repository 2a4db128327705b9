/*
 * testctx.h - the one context of the suites that share one for all their
 * tests: cmocka_run_group_tests(tests, tu_context_setup,
 * tu_context_teardown) creates it before the first test and destroys it
 * after the last (testutil.c). Suites that make their own contexts do not
 * include this, so that theirs shadow nothing.
 */
#ifndef SW_TESTCTX_H
#define SW_TESTCTX_H

#include "shearwarp.h"

extern sw_context *ctx;
int tu_context_setup(void **state);
int tu_context_teardown(void **state);

#endif /* SW_TESTCTX_H */
