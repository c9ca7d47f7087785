/* test_determinism.c - one thread and several give the same bits: the threaded force loop
 * stores the forces on the particles another thread's rows reach (the band) and adds them per
 * particle in exactly the order the one-thread loop does (src/core/dem_rows.c). Checked on dense packings that compress against walls (with
 * every physics component on) and that shear in a periodic cell, over enough steps for
 * neighbour rebuilds, slot reordering and history carrying to happen many times; and the pair
 * constants formed in the loop give the same bits as the stored ones, and the AVX-512 build of
 * the loops the same as the base build. */
#include "test_util.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dem_rows.h"
#include "dem_world.h"

/* The packing of test_util.h on `threads` threads, with van der Waals (vdw) and dashpots
 * (damping) as asked. */
static dem_world *packing(int threads, int periodic, int vdw, int damping) {
    const int nx = 48, ny = 48;
    dem_world *w = dem_world_create(nx * ny);
    dem_world_set_threads(w, threads);
    /* the threaded path forced on this small world (64 disks a thread), and kept even when one
     * thread would be faster */
    dem_world_set_thread_policy(w, 64, 0);
    dem_material *m = dem_world_edit_material(w);
    m->density = 2650;
    m->kn = 1e8;
    m->ks = 5e7;
    m->mu = 0.5;
    m->beta = 0.8;
    m->zeta_r = 1.0;
    m->rolling = 1;
    m->local_damping = damping ? 0.3 : 0.0;
    /* damping 1: ratio dashpots; 2: mass-proportional ones of about the same ratios for these
     * grains (cn = eta_n m*, ct = 0.5 cn, cr = gamma_roll R*^2) */
    m->zeta_n = damping == 1 ? 0.2 : 0.0;
    m->zeta_t = damping == 1 ? 0.1 : 0.0;
    m->zeta_roll = damping == 1 ? 0.1 : 0.0;
    if (damping == 2) {
        m->dashpot = DEM_DASHPOT_MASS;
        m->eta_n = 3.1e5;
        m->xt = 0.5;
        m->gamma_roll = 17.0;
    }
    test_packing_fill(w, nx, ny, periodic, vdw, 42);
    return w;
}

/* schedule: b's thread count at step s (NULL: always 2); b_policy: where b's pair loop takes
 * the per-entry constants from (a always reads them from the arrays); b_keep: b's
 * keep.forces (0: b consumes its forces where it integrates them, a keeps them). */
static void compare_keep(int periodic, int vdw, int damping, int (*schedule)(int), int b_policy,
                         int a_simd, int b_simd, int b_rs, int b_keep) {
    dem_world *a = packing(1, periodic, vdw, damping), *b = packing(2, periodic, vdw, damping);
    a->pk_policy = DEM_PK_STORED;
    b->pk_policy = b_policy;
    a->simd = a_simd;
    b->simd = b_simd;
    a->rs_policy = DEM_RS_OFF;
    b->rs_policy = b_rs;
    b->keep.forces = b_keep;
    for (int s = 0; s < 2000; s++) {
        if (schedule) b->threads = schedule(s);
        dem_status sa = dem_world_step(a), sb = dem_world_step(b);
        if (sa != DEM_OK) print_error("%s\n", a->err);
        assert_int_equal(sa, DEM_OK);
        assert_int_equal(sb, DEM_OK);
    }
    assert_true(a->rebuilds > 5);
    assert_int_equal(b->pk_formed, b_policy == DEM_PK_FORMED);
    assert_int_equal(b->row_sums, b_rs == DEM_RS_ON);
    if (!schedule) assert_true(b->plan_threads == 2 && b->n_band > 0); /* the threaded path ran */
    assert_true(a->nb_n > 0);
    assert_int_equal(a->rebuilds, b->rebuilds);
    assert_memory_equal(a->id, b->id, (size_t)a->n * sizeof *a->id);
    assert_memory_equal(a->b, b->b, (size_t)a->n * sizeof *a->b);
    if (b_keep) {
        assert_memory_equal(a->f, b->f, (size_t)a->n * sizeof *a->f);
    } else {
        /* b consumed its forces (the row-sum loops do: dem_step.c), a kept them */
        assert_int_equal(b->f_consume, b_rs == DEM_RS_ON);
        int a_nonzero = 0, b_nonzero = 0;
        for (int i = 0; i < a->n; i++) {
            a_nonzero += a->f[i].fx != 0.0 || a->f[i].fy != 0.0 || a->f[i].t != 0.0;
            b_nonzero += b->f[i].fx != 0.0 || b->f[i].fy != 0.0 || b->f[i].t != 0.0;
        }
        assert_true(a_nonzero > a->n / 2);
        assert_int_equal(b_nonzero, b->f_consume ? 0 : a_nonzero);
    }
    assert_memory_equal(a->theta, b->theta, (size_t)a->n * sizeof *a->theta);
    assert_int_equal(a->nb_n, b->nb_n);
    assert_memory_equal(a->nb, b->nb, (size_t)a->nb_n * sizeof *a->nb);
    for (int k = 0; k < a->n_walls; k++) {
        assert_true(a->walls[k].fx == b->walls[k].fx && a->walls[k].fy == b->walls[k].fy);
    }
    /* there was something to get wrong: contacts carrying tangential history at the end */
    int with_history = 0;
    for (int p = 0; p < a->nb_n; p++) with_history += a->nb[p].ft != 0.0;
    assert_true(with_history > a->n / 4);
    dem_world_destroy(a);
    dem_world_destroy(b);
}

/* Both worlds run the pair loops the CPU is best at (AVX-512 where it has it, dem_world.c). */
static void compare_full(int periodic, int vdw, int damping, int (*schedule)(int), int b_policy,
                         int a_simd, int b_simd, int b_rs) {
    compare_keep(periodic, vdw, damping, schedule, b_policy, a_simd, b_simd, b_rs, 1);
}

static void compare_policy(int periodic, int vdw, int damping, int (*schedule)(int), int b_policy) {
    const int simd = dem_rows_avx512_available() ? DEM_SIMD_AVX512 : DEM_SIMD_BASE;
    compare_full(periodic, vdw, damping, schedule, b_policy, simd, simd, DEM_RS_OFF);
}

static void compare_schedule(int periodic, int vdw, int damping, int (*schedule)(int)) {
    compare_policy(periodic, vdw, damping, schedule, DEM_PK_STORED);
}
static void compare(int periodic, int vdw, int damping) {
    compare_schedule(periodic, vdw, damping, NULL);
}

/* The step may change its team between steps (dem_step.c picks one thread while it is
 * faster): 1, 2 and 3 threads in turn, the plan remade at each change, still the same bits. */
static int rotate(int s) { return 1 + (s / 7) % 3; }

static void switching_threads_periodic(void **s) {
    (void)s;
    compare_schedule(1, 1, 1, rotate);
}
static void switching_threads_walls(void **s) {
    (void)s;
    compare_schedule(0, 1, 1, rotate);
}

/* Three threads: two bands, and a band that is also near a wall. */
static int three(int s) {
    (void)s;
    return 3;
}
static void three_threads_walls(void **s) {
    (void)s;
    compare_schedule(0, 0, 1, three);
}

static void walls_all_physics(void **s) {
    (void)s;
    compare(0, 1, 1);
}
static void walls_plain(void **s) {
    (void)s;
    compare(0, 0, 0);
}
static void periodic_shear(void **s) {
    (void)s;
    compare(1, 0, 1);
}
static void periodic_shear_vdw(void **s) {
    (void)s;
    compare(1, 1, 0);
}

/* The pair constants (contact width, the three dashpot coefficients) formed in the loop from
 * the two bodies instead of read from the arrays (dem_force.c, what large worlds do): the same
 * expressions, so the same bits, with walls (every component on) and in the sheared cell,
 * one thread against two with threads switching. */
static void formed_constants_walls(void **s) {
    (void)s;
    compare_policy(0, 1, 1, NULL, DEM_PK_FORMED);
}
static void formed_constants_periodic(void **s) {
    (void)s;
    compare_policy(1, 1, 1, rotate, DEM_PK_FORMED);
}

/* The mass-proportional dashpots (dem_contact.h: the loop stores B and cn, forms ct and cr from
 * them): one thread against two, stored against formed constants, with walls and every
 * component on, and in the sheared cell with threads switching and the row sums. */
static void mass_dashpots_walls(void **s) {
    (void)s;
    compare(0, 1, 2);
}
static void mass_dashpots_formed_periodic(void **s) {
    (void)s;
    compare_policy(1, 0, 2, rotate, DEM_PK_FORMED);
}
static void mass_dashpots_row_sums(void **s) {
    (void)s;
    const int simd = dem_rows_avx512_available() ? DEM_SIMD_AVX512 : DEM_SIMD_BASE;
    compare_full(1, 1, 2, rotate, DEM_PK_FORMED, DEM_SIMD_BASE, simd, DEM_RS_ON);
}

/* The AVX-512 build of the pair loops (dem_rows.c compiled for x86-64-v4) against the base
 * build: the same operations without FMA, so the same bits, whatever the lane width. Walls
 * with every component on, stored constants; the sheared cell with formed constants and
 * threads switching. Skipped where the CPU (or valgrind) has no AVX-512. */
static void avx512_walls(void **s) {
    (void)s;
    if (!dem_rows_avx512_available()) {
        print_message("no AVX-512 here: only the base loops run, nothing to compare\n");
        skip();
    }
    compare_full(0, 1, 1, NULL, DEM_PK_STORED, DEM_SIMD_BASE, DEM_SIMD_AVX512, DEM_RS_OFF);
}
static void avx512_periodic(void **s) {
    (void)s;
    if (!dem_rows_avx512_available()) skip();
    compare_full(1, 1, 1, rotate, DEM_PK_FORMED, DEM_SIMD_BASE, DEM_SIMD_AVX512, DEM_RS_OFF);
}

/* The scatter finishing rows from per-block sums (dem_rows.c, what large worlds do) against the
 * per-row branch: the same additions in the same order, so the same bits; with walls and
 * every component on, and in the sheared cell with formed constants and threads switching. */
static void row_sums_walls(void **s) {
    (void)s;
    const int simd = dem_rows_avx512_available() ? DEM_SIMD_AVX512 : DEM_SIMD_BASE;
    compare_full(0, 1, 1, NULL, DEM_PK_STORED, simd, simd, DEM_RS_ON);
}
static void row_sums_periodic(void **s) {
    (void)s;
    compare_full(1, 1, 1, rotate, DEM_PK_FORMED, DEM_SIMD_BASE, DEM_SIMD_BASE, DEM_RS_ON);
}

/* keep.forces = 0 (free scenes): the row-sum loops consume each force where they integrate
 * it and leave w->f zero, so the next step skips its clear. The same bits as a world that
 * keeps its forces: with walls (whose particles are integrated after the wall forces) and two
 * threads (whose band particles are integrated after the barrier), and in the sheared cell
 * with threads switching. Without row sums nothing is consumed and the forces stay. */
static void forces_left_zero_walls(void **s) {
    (void)s;
    const int simd = dem_rows_avx512_available() ? DEM_SIMD_AVX512 : DEM_SIMD_BASE;
    compare_keep(0, 1, 1, NULL, DEM_PK_STORED, simd, simd, DEM_RS_ON, 0);
}
static void forces_left_zero_periodic(void **s) {
    (void)s;
    const int simd = dem_rows_avx512_available() ? DEM_SIMD_AVX512 : DEM_SIMD_BASE;
    compare_keep(1, 1, 2, rotate, DEM_PK_FORMED, simd, simd, DEM_RS_ON, 0);
}
static void forces_kept_without_row_sums(void **s) {
    (void)s;
    compare_keep(1, 0, 2, NULL, DEM_PK_STORED, DEM_SIMD_BASE, DEM_SIMD_BASE, DEM_RS_OFF, 0);
}

/* dem_world_setup builds the first list and plans the loop before the clock starts
 * (benchmarks): the first step then has no rebuild left to do, and the results are the same
 * bits as a world that leaves the set-up to its first step. */
static void setup_before_the_clock(void **s) {
    (void)s;
    dem_world *a = packing(1, 1, 0, 1), *b = packing(1, 1, 0, 1);
    assert_int_equal(dem_world_setup(b), DEM_OK);
    assert_int_equal(b->rebuilds, 1);
    assert_int_equal(b->plan_threads, 1);
    assert_int_equal(dem_world_step(b), DEM_OK);
    assert_int_equal(b->rebuilds, 1); /* the step found the list built */
    assert_int_equal(dem_world_step(a), DEM_OK);
    for (int k = 1; k < 300; k++) {
        assert_int_equal(dem_world_step(a), DEM_OK);
        assert_int_equal(dem_world_step(b), DEM_OK);
    }
    assert_true(a->rebuilds > 2);
    assert_int_equal(a->rebuilds, b->rebuilds);
    assert_memory_equal(a->b, b->b, (size_t)a->n * sizeof *a->b);
    assert_memory_equal(a->nb, b->nb, (size_t)a->nb_n * sizeof *a->nb);
    dem_world_destroy(a);
    dem_world_destroy(b);
}

/* A body is one cache line (dem_world.h): the array starts on a line boundary at every size,
 * where calloc's blocks start 16 bytes past one and every body would span two. */
static void bodies_start_on_a_cache_line(void **s) {
    (void)s;
    const int caps[] = {1, 3, 4000, 40000, 400000};
    for (size_t k = 0; k < sizeof caps / sizeof caps[0]; k++) {
        dem_world *w = dem_world_create(caps[k]);
        assert_non_null(w);
        assert_int_equal(sizeof *w->b, 64);
        assert_int_equal((uintptr_t)w->b % 64, 0);
        assert_true(w->b[w->cap - 1].x == 0.0 && w->b[0].inv_m == 0.0); /* zeroed */
        dem_world_destroy(w);
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(walls_all_physics),
        cmocka_unit_test(walls_plain),
        cmocka_unit_test(periodic_shear),
        cmocka_unit_test(periodic_shear_vdw),
        cmocka_unit_test(switching_threads_periodic),
        cmocka_unit_test(switching_threads_walls),
        cmocka_unit_test(three_threads_walls),
        cmocka_unit_test(formed_constants_walls),
        cmocka_unit_test(formed_constants_periodic),
        cmocka_unit_test(mass_dashpots_walls),
        cmocka_unit_test(mass_dashpots_formed_periodic),
        cmocka_unit_test(mass_dashpots_row_sums),
        cmocka_unit_test(avx512_walls),
        cmocka_unit_test(avx512_periodic),
        cmocka_unit_test(row_sums_walls),
        cmocka_unit_test(row_sums_periodic),
        cmocka_unit_test(forces_left_zero_walls),
        cmocka_unit_test(forces_left_zero_periodic),
        cmocka_unit_test(forces_kept_without_row_sums),
        cmocka_unit_test(setup_before_the_clock),
        cmocka_unit_test(bodies_start_on_a_cache_line),
    };
    return cmocka_run_group_tests_name("determinism across thread counts", tests, NULL, NULL);
}
