/* test_sample.c - prepare once, shear many (src/core/bx_sample.c): a biaxial test sheared
 * from the consolidated sample it saved gives the same rows, bits and all, as the test that
 * prepared it, and the same step counts and consolidated state; the sample sheared at another
 * confining stress and on the Moon is consolidated again first (its first row holds the new
 * sigma3 within the static tolerance of the consolidation, 1 %); a sample of other grains or
 * another material is refused by name. */
#include "test_util.h"

#include <string.h>
#include <unistd.h>

#include "bx_test.h"

static char path[256];

static bx_config small(void) {
    bx_config c;
    bx_config_defaults(&c);
    c.particles = 200;
    c.void_ratio = 0.26;
    c.sigma3 = 10e3;
    c.strain_rate = 3.0;
    c.max_axial_strain = 0.01;
    c.output_every = 500;
    c.seed = 5;
    return c;
}

static void same_rows(const bx_result *a, const bx_result *b) {
    assert_int_equal(a->n_rows, b->n_rows);
    assert_memory_equal(a->rows, b->rows, (size_t)a->n_rows * sizeof *a->rows);
    assert_int_equal(a->steps, b->steps);
    assert_int_equal(a->shear_steps, b->shear_steps);
    assert_memory_equal(&a->void_ratio_initial, &b->void_ratio_initial, sizeof(double));
    assert_memory_equal(&a->height0, &b->height0, sizeof(double));
    assert_memory_equal(&a->love_weber_sigma3, &b->love_weber_sigma3, sizeof(double));
}

static void sheared_from_its_sample(void **st) {
    (void)st;
    bx_config c = small();
    bx_result a, b;
    int rc = bx_run_sample(&c, &a, NULL, NULL, 0, path, NULL);
    if (rc) print_error("%s\n", a.err);
    assert_int_equal(rc, 0);
    rc = bx_run_sample(&c, &b, NULL, NULL, 0, NULL, path);
    if (rc) print_error("%s\n", b.err);
    assert_int_equal(rc, 0);
    same_rows(&a, &b);
    /* and the test without any sample file is the same test */
    bx_result p;
    assert_int_equal(bx_run(&c, &p, NULL, NULL, 0), 0);
    same_rows(&a, &p);
    bx_result_free(&a);
    bx_result_free(&b);
    bx_result_free(&p);
}

static void other_loading_consolidates_again(void **st) {
    (void)st;
    bx_config c = small();
    bx_result a;
    assert_int_equal(bx_run_sample(&c, &a, NULL, NULL, 0, path, NULL), 0);
    bx_config m = c;
    m.sigma3 = 5e3;
    m.env.gy = -1.62;
    m.env.vdw = 1;
    m.env.hamaker = 4.3e-20;
    m.env.micro_separation = 10e-9;
    bx_result b;
    int rc = bx_run_sample(&m, &b, NULL, NULL, 0, NULL, path);
    if (rc) print_error("%s\n", b.err);
    assert_int_equal(rc, 0);
    assert_rel(b.rows[0].sigma3, m.sigma3, 0.01);
    assert_rel(b.rows[0].sigma1, m.sigma3, 0.01);
    assert_true(b.steps > a.steps - a.shear_steps); /* the consolidation's steps were added */
    bx_result_free(&a);
    bx_result_free(&b);
}

static void other_grains_refused(void **st) {
    (void)st;
    bx_config c = small();
    c.prep_only = 1;
    bx_result a;
    assert_int_equal(bx_run_sample(&c, &a, NULL, NULL, 0, path, NULL), 0);
    bx_result_free(&a);
    bx_config o = small();
    o.seed = 6;
    bx_result b;
    assert_int_equal(bx_run_sample(&o, &b, NULL, NULL, 0, NULL, path), -1);
    assert_non_null(strstr(b.err, "sample.seed = 5, this test has 6"));
    bx_result_free(&b);
    o = small();
    o.mat.mu = 0.5;
    assert_int_equal(bx_run_sample(&o, &b, NULL, NULL, 0, NULL, path), -1);
    assert_non_null(strstr(b.err, "material.mu = 0.80000000000000004"));
    bx_result_free(&b);
}

int main(void) {
    snprintf(path, sizeof path, "/tmp/regolith_test_sample_%ld.state", (long)getpid());
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sheared_from_its_sample),
        cmocka_unit_test(other_loading_consolidates_again),
        cmocka_unit_test(other_grains_refused),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    unlink(path);
    return rc;
}
