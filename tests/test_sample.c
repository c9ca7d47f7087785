/* test_sample.c - prepare once, shear many (src/core/bx_sample.c): a biaxial test sheared
 * from the consolidated sample it saved gives the same rows, bits and all, as the test that
 * prepared it, and the same step counts and consolidated state; the sample sheared at another
 * confining stress and on the Moon is consolidated again first (its first row holds the new
 * sigma3 within the static tolerance of the consolidation, 1 %); a test stopped mid-shear goes
 * on from its checkpoint to the rows of the test never stopped, bits and all, and periodic
 * checkpoints change nothing; a sample of other grains or another material, or a checkpoint of
 * another loading, is refused by name. */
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

/* A test that saves its sample at path; one that shears the sample at path. */
static int run_save(const bx_config *c, bx_result *r) {
    const bx_files f = {.save_sample = path};
    return bx_run_files(c, r, NULL, NULL, 0, &f);
}
static int run_from(const bx_config *c, bx_result *r) {
    const bx_files f = {.from_sample = path};
    return bx_run_files(c, r, NULL, NULL, 0, &f);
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
    int rc = run_save(&c, &a);
    if (rc) print_error("%s\n", a.err);
    assert_int_equal(rc, 0);
    rc = run_from(&c, &b);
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
    assert_int_equal(run_save(&c, &a), 0);
    bx_config m = c;
    m.sigma3 = 5e3;
    m.env.gy = -1.62;
    m.env.vdw = 1;
    m.env.hamaker = 4.3e-20;
    m.env.micro_separation = 10e-9;
    bx_result b;
    int rc = run_from(&m, &b);
    if (rc) print_error("%s\n", b.err);
    assert_int_equal(rc, 0);
    assert_rel(b.rows[0].sigma3, m.sigma3, 0.01);
    assert_rel(b.rows[0].sigma1, m.sigma3, 0.01);
    assert_true(b.steps > a.steps - a.shear_steps); /* the consolidation's steps were added */
    bx_result_free(&a);
    bx_result_free(&b);
}

/* Stops the test at its third shear row, as Ctrl-C does through the program's observer. */
static int stop_at_third_row(void *user, const bx_state *s) {
    (void)user;
    return s->phase == BX_SHEAR && s->new_row && s->res->n_rows == 3;
}

static void shear_checkpoint_same_bits(void **st) {
    (void)st;
    bx_config c = small();
    c.max_axial_strain = 0.02;
    char ckpt[300];
    snprintf(ckpt, sizeof ckpt, "%s.ckpt", path);
    bx_result a, b, r, p;
    assert_int_equal(bx_run(&c, &a, NULL, NULL, 0), 0);
    /* stopped mid-shear: the checkpoint is written, the test fails as interrupted */
    bx_files f = {.checkpoint = ckpt};
    assert_int_equal(bx_run_files(&c, &b, stop_at_third_row, NULL, 0, &f), -1);
    assert_non_null(strstr(b.err, "interrupted during shear (checkpoint written)"));
    assert_int_equal(access(ckpt, R_OK), 0);
    /* going on from it: the rows, steps and summary figures of the test never stopped */
    const bx_files g = {.checkpoint = ckpt, .resume = ckpt};
    int rc = bx_run_files(&c, &r, NULL, NULL, 0, &g);
    if (rc) print_error("%s\n", r.err);
    assert_int_equal(rc, 0);
    assert_true(a.n_rows > 6);
    same_rows(&a, &r);
    assert_memory_equal(&a.max_servo_error, &r.max_servo_error, sizeof(double));
    assert_int_equal(access(ckpt, F_OK), -1); /* removed once the test ended */
    /* periodic checkpoints change nothing either */
    const bx_files h = {.checkpoint = ckpt, .checkpoint_steps = 777};
    assert_int_equal(bx_run_files(&c, &p, NULL, NULL, 0, &h), 0);
    same_rows(&a, &p);
    /* another loading is refused by name */
    bx_config o = c;
    o.strain_rate = 2.0;
    bx_result q;
    bx_result_free(&b);
    assert_int_equal(bx_run_files(&c, &b, stop_at_third_row, NULL, 0, &f), -1);
    assert_int_equal(bx_run_files(&o, &q, NULL, NULL, 0, &g), -1);
    assert_non_null(strstr(q.err, "biaxial.strain_rate = 3, this test has 2"));
    remove(ckpt);
    bx_result_free(&a);
    bx_result_free(&b);
    bx_result_free(&r);
    bx_result_free(&p);
    bx_result_free(&q);
}

static void other_grains_refused(void **st) {
    (void)st;
    bx_config c = small();
    c.prep_only = 1;
    bx_result a;
    assert_int_equal(run_save(&c, &a), 0);
    bx_result_free(&a);
    bx_config o = small();
    o.seed = 6;
    bx_result b;
    assert_int_equal(run_from(&o, &b), -1);
    assert_non_null(strstr(b.err, "sample.seed = 5, this test has 6"));
    bx_result_free(&b);
    o = small();
    o.mat.mu = 0.5;
    assert_int_equal(run_from(&o, &b), -1);
    assert_non_null(strstr(b.err, "material.mu = 0.80000000000000004"));
    bx_result_free(&b);
}

int main(void) {
    snprintf(path, sizeof path, "/tmp/regolith_test_sample_%ld.state", (long)getpid());
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sheared_from_its_sample),
        cmocka_unit_test(other_loading_consolidates_again),
        cmocka_unit_test(shear_checkpoint_same_bits),
        cmocka_unit_test(other_grains_refused),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    unlink(path);
    return rc;
}
