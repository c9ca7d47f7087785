/* test_vtk.c - the ParaView series ([output] vtk = on, src/core/io_vtk.c) as a user gets it
 * from `regolith run`: for a free scene (grains settling on a floor under lunar gravity with
 * van der Waals adhesion, three walls) the collection and its files, their binary layout
 * (each appended array's byte count matches what its XML element declares), no temporaries
 * left; then the files read back by VTK's own reader (python3-vtk9, tests/vtk_check.py,
 * installed here when missing; skipped with a message where it cannot be) and compared with
 * the run's final_particles.csv, the input radii and Jiang's normal law with the cut van der
 * Waals plate law. A biaxial scene writes one series per test. Run from the top folder. */
#include "test_util.h"

#include <stdarg.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static char tmp[256];
static char out[65536];

#define run(...) test_run(out, sizeof out, __VA_ARGS__)

static int setup(void **state) {
    (void)state;
    if (test_dir_make(tmp, sizeof tmp, "test_vtk")) return -1;
    return access("./regolith", X_OK);
}

static int teardown(void **state) {
    (void)state;
    return test_dir_remove(tmp);
}

/* The pile: 12 x 8 disks of radius 0.500 to 0.509 mm on a square lattice 1 mm apart, between a
 * floor and two side walls, every disk pressing on its neighbours and the walls by up to 9 um
 * from the start. Lunar gravity and a micro-separation of 4 nm: where the overlap is below
 * Fv0 / kn (3.6 um) a contact is held in tension by van der Waals. */
static const double kn = 1e7, beta = 2.0, hamaker = 4.3e-20, D = 4e-9, cutf = 0.01;

static void write_scene(void) {
    char path[400];
    snprintf(path, sizeof path, "%s/pile.csv", tmp);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("x,y,r,vx,vy,omega\n", f);
    for (int k = 0; k < 96; k++) {
        const double r = 0.500e-3 + 0.001e-3 * ((k * 37) % 10);
        fprintf(f, "%.17g,%.17g,%.17g,0,0,0\n", 0.5e-3 + 1.0e-3 * (k % 12),
                0.5e-3 + 1.0e-3 * (k / 12), r);
    }
    fclose(f);
    snprintf(path, sizeof path, "%s/pile.scene", tmp);
    f = fopen(path, "w");
    assert_non_null(f);
    fprintf(
        f,
        "[scene]\nname = pile\ntype = free\n[environment]\npreset = moon\nmicro_separation = %g\n"
        "[material]\nkn = %g\nbeta = %g\nzeta_n = 0.3\n[particles]\nfile = pile.csv\n"
        "[wall]\nfrom = -0.0001 0\nto = 0.0121 0\n[wall]\nfrom = 0 0\nto = 0 0.01\n"
        "[wall]\nfrom = 0.012 0\nto = 0.012 0.01\n"
        "[run]\nduration = 3e-4\noutput_every = 4000\ntrajectory = off\n[output]\nvtk = on\n",
        D, kn, beta);
    fclose(f);
}

/* Each appended array of a .vtp: the UInt64 count at the offset its element names, the
 * counts adding up to the block, the file ending right after it. */
static void check_layout(const char *path, long *n_points) {
    size_t len;
    char *b = test_read_file(path, &len);
    assert_non_null(b);
    assert_non_null(strstr(b, "header_type=\"UInt64\""));
    const char *piece = strstr(b, "NumberOfPoints=\"");
    assert_non_null(piece);
    *n_points = atol(piece + 16);
    const char *app = strstr(b, "<AppendedData encoding=\"raw\">");
    assert_non_null(app);
    const char *under = strchr(app, '_');
    assert_non_null(under);
    const unsigned char *data = (const unsigned char *)under + 1;
    uint64_t pos = 0;
    int arrays = 0;
    for (const char *q = strstr(b, "offset=\""); q && q < app; q = strstr(q + 1, "offset=\"")) {
        const uint64_t off = strtoull(q + 8, NULL, 10);
        assert_int_equal(off, pos); /* consecutive, in element order */
        uint64_t nb;
        assert_true((size_t)(data - (const unsigned char *)b) + pos + 8 <= len);
        memcpy(&nb, data + pos, 8);
        pos += 8 + nb;
        arrays++;
    }
    assert_true(arrays >= 5);
    const char *tail = (const char *)data + pos;
    assert_true((size_t)(tail - b) < len);
    assert_int_equal(strncmp(tail, "\n  </AppendedData>\n</VTKFile>\n", 30), 0);
    assert_int_equal((size_t)(tail - b) + 30, len);
    free(b);
}

/* Debian's python3 (the one python3-vtk9 installs into), not another python3 found first on
 * the PATH. */
#define PY "/usr/bin/python3"

static int have_vtk_python(void) {
    if (run(PY " -c 'import vtk' ") == 0) return 1;
    run("(apt-get install -y -qq python3-vtk9 || (apt-get update -qq && apt-get install -y -qq "
        "python3-vtk9)) "
        ">/dev/null 2>&1");
    return run(PY " -c 'import vtk' ") == 0;
}

static void free_scene_series(void **st) {
    (void)st;
    write_scene();
    int rc = run("./regolith run %s/pile.scene -o %s/out --quiet --no-render", tmp, tmp);
    if (rc) print_error("%s\n", out);
    assert_int_equal(rc, 0);
    /* The collection: 3 parts per step, steps 0, 4000, 8000, ... and the last. */
    char path[600];
    snprintf(path, sizeof path, "%s/out/vtk/moon.pvd", tmp);
    char *pvd = test_read_file(path, NULL);
    assert_non_null(pvd);
    int sets = 0;
    for (const char *q = strstr(pvd, "<DataSet"); q; q = strstr(q + 1, "<DataSet")) sets++;
    assert_true(sets >= 6 && sets % 3 == 0);
    assert_non_null(strstr(pvd, "file=\"moon/particles_000000000.vtp\""));
    assert_non_null(strstr(pvd, "file=\"moon/particles_000004000.vtp\""));
    free(pvd);
    long np;
    snprintf(path, sizeof path, "%s/out/vtk/moon/particles_000004000.vtp", tmp);
    check_layout(path, &np);
    assert_int_equal(np, 96);
    snprintf(path, sizeof path, "%s/out/vtk/moon/contacts_000004000.vtp", tmp);
    check_layout(path, &np);
    assert_true(np >
                2 * 96); /* two points per contact; a settled pile has more than one per grain */
    snprintf(path, sizeof path, "%s/out/vtk/moon/walls_000004000.vtp", tmp);
    check_layout(path, &np);
    assert_int_equal(np, 6);
    assert_int_equal(
        run("ls -a %s/out/vtk %s/out/vtk/moon | grep -c '\\.tmp\\.' || true", tmp, tmp), 0);
    assert_int_equal(atoi(out), 0);

    if (!have_vtk_python()) {
        printf("test_vtk: SKIPPED reading back with VTK: python3-vtk9 is not installed and could "
               "not be "
               "installed (apt-get install python3-vtk9)\n");
        skip();
    }
    rc = run(PY " tests/vtk_check.py %s/out moon %s/pile.csv %g %g %g %g %g 3", tmp, tmp, kn, beta,
             hamaker, D, cutf);
    printf("%s", out);
    assert_int_equal(rc, 0);
    /* the scene is meant to show adhesion: some contacts must be held in tension */
    assert_null(strstr(out, ", 0 in van der Waals tension"));
}

static void biaxial_series_per_test(void **st) {
    (void)st;
    int rc = run(
        "./regolith run scenes/small.scene -o %s/bx --quiet --no-render --set sample.particles=100 "
        "--set sample.void_ratio=0.26 --set biaxial.max_axial_strain=0.004 --set "
        "biaxial.strain_rate=3 "
        "--set 'biaxial.confining=5e3 10e3' --set run.output_every=500 --set output.vtk=on "
        "--set output.vtk_every=5000",
        tmp);
    if (rc) print_error("%s\n", out);
    assert_int_equal(rc, 0);
    char path[600];
    const char *names[2] = {"earth_5kPa", "earth_10kPa"};
    for (int k = 0; k < 2; k++) {
        snprintf(path, sizeof path, "%s/bx/vtk/%s.pvd", tmp, names[k]);
        char *pvd = test_read_file(path, NULL);
        if (!pvd) print_error("no %s\n", path);
        assert_non_null(pvd);
        int sets = 0;
        for (const char *q = strstr(pvd, "<DataSet"); q; q = strstr(q + 1, "<DataSet")) sets++;
        assert_true(sets >= 6 && sets % 3 == 0); /* preparation and shear, every 5000 steps */
        free(pvd);
        long np;
        snprintf(path, sizeof path, "%s/bx/vtk/%s/walls_000005000.vtp", tmp, names[k]);
        check_layout(path, &np);
        assert_int_equal(np, 8); /* the four walls of the box */
        snprintf(path, sizeof path, "%s/bx/vtk/%s/particles_000005000.vtp", tmp, names[k]);
        check_layout(path, &np);
        assert_int_equal(np, 100);
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(free_scene_series),
        cmocka_unit_test(biaxial_series_per_test),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
