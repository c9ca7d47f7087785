/* test_hardening.c - untrusted input: every way in that once crashed, hung, wrote out of
 * bounds or was silently misread (docs/robustness.md) is refused with a message naming the
 * file and line, or the parameter, or handled without a crash. */
#include "test_util.h"

#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dem_world.h"
#include "scene.h"
#include "scene_build.h"

static char dir[256];
static scene S;
static char err[4096];

static int setup(void **state) {
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/regolith_test_hardening_%ld", (long)getpid());
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf %s && mkdir -p %s", dir, dir);
    return system(cmd);
}

static int teardown(void **state) {
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd);
}

/* Write n bytes (NULs allowed) to dir/name; returns the path (static). */
static const char *put(const char *name, const char *bytes, size_t n) {
    static char path[2][512];
    static int k;
    k ^= 1;
    snprintf(path[k], sizeof path[k], "%s/%s", dir, name);
    FILE *f = fopen(path[k], "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(bytes, 1, n, f), n);
    fclose(f);
    return path[k];
}
#define PUT(name, lit) put(name, lit, sizeof lit - 1)

static void load_fails(const char *path, const char *frag1, const char *frag2) {
    err[0] = 0;
    int rc = scene_load(path, NULL, 0, &S, err, sizeof err);
    if (rc == 0 || !strstr(err, frag1) || (frag2 && !strstr(err, frag2))) {
        print_error("rc %d, message '%s', expected '%s'%s%s\n", rc, err, frag1,
                    frag2 ? " and " : "", frag2 ? frag2 : "");
        fail();
    }
}

static void no_control_bytes(const char *msg) {
    for (const unsigned char *c = (const unsigned char *)msg; *c; c++)
        if (*c < 0x20 || *c == 0x7f) {
            print_error("raw control byte 0x%02x in '%s'\n", *c, msg);
            fail();
        }
}

/* A header after a byte inih skips (BOM, \f, \v, \r) is a header to the line reader too: the
 * [wall] keys land in walls[0], never walls[-1] beside [cell] and [run]. */
static void header_after_skipped_bytes(void **st) {
    (void)st;
    PUT("collision.csv",
        "x,y,r,vx,vy,omega\n-0.003,0.0002,0.001,0.2,0,0\n0.003,-0.0002,0.001,-0.2,0,0\n");
    const char *lead[] = {"\xEF\xBB\xBF",   "\f", "\v", "\r", "\xEF\xBB\xBF\xEF\xBB\xBF",
                          " \f\xEF\xBB\xBF"};
    for (size_t i = 0; i < sizeof lead / sizeof lead[0]; i++) {
        char text[512];
        int n = snprintf(text, sizeof text,
                         "%s[wall]\nfrom = 0.1 0.05\nto = 0.05 0\n[scene]\ntype = free\n"
                         "[particles]\nfile = collision.csv\n[run]\nduration = 0.001\n",
                         lead[i]);
        const char *path = put("w.scene", text, (size_t)n);
        if (scene_load(path, NULL, 0, &S, err, sizeof err)) {
            print_error("lead %zu: %s\n", i, err);
            fail();
        }
        assert_int_equal(S.n_walls, 1);
        assert_close(S.walls[0].from[0], 0.1, 0);
        assert_close(S.walls[0].to[1], 0.0, 0);
        assert_int_equal(S.periodic, 0);
        assert_close(S.cell_size[0], 0.0, 0);
    }
    load_fails(PUT("u.scene", "[scene]\n\f[no_such_section]\nanything = at all\n"), "u.scene:2:",
               "unknown section [no_such_section]");
    load_fails(PUT("v.scene", "[scene]\n\r\v[materal]\nmu = 0.3\n"),
               "v.scene:2:", "unknown section [materal]");
}

/* Every integer key is checked against the type it lands in (output_every ends in an int). */
static void integers_fit_their_type(void **st) {
    (void)st;
    const char *path = PUT("i.scene", "[scene]\nname = i\n");
    const char *sets[][1] = {{"run.output_every=4294967296"}, {"run.output_every=2147483648"},
                             {"sample.particles=4294967300"}, {"run.threads=-4294967295"},
                             {"particles.replicate=99999999999999999999 1"}};
    for (size_t i = 0; i < sizeof sets / sizeof sets[0]; i++) {
        err[0] = 0;
        if (scene_load(path, sets[i], 1, &S, err, sizeof err) == 0 || !strstr(err, sets[i][0])) {
            print_error("%s: accepted or unnamed: '%s'\n", sets[i][0], err);
            fail();
        }
    }
    const char *ok[] = {"run.output_every=2147483647"};
    assert_int_equal(scene_load(path, ok, 1, &S, err, sizeof err), 0);
    assert_int_equal(S.output_every, 2147483647L);
}

/* Only regular files are read; an empty scene is an error, not the default test. */
static void only_regular_files(void **st) {
    (void)st;
    load_fails("/dev/zero", "/dev/zero: is a character device", "regular file");
    load_fails(dir, "is a directory", NULL);
    char fifo[512];
    snprintf(fifo, sizeof fifo, "%s/fifo", dir);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    load_fails(fifo, "is a FIFO", NULL); /* and returns: no writer is waited for */
    load_fails(PUT("empty.scene", ""), "empty.scene: the scene file is empty", NULL);
    load_fails(PUT("blank.scene", "\n  # only a comment\n\n"),
               "blank.scene: the scene file is empty", NULL);
    char big[(1 << 20) + 16];
    memset(big, '#', sizeof big);
    load_fails(put("big.scene", big, sizeof big), "big.scene: the scene file is",
               "bytes, more than");
    scene_particles p;
    assert_int_equal(scene_particles_load("/dev/zero", &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "/dev/zero: is a character device"));
    assert_int_equal(scene_particles_load_lammps(fifo, &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "is a FIFO"));
    /* the scene names a device: refused when the particles are read */
    assert_int_equal(
        scene_load(PUT("z.scene", "[scene]\ntype = free\n[particles]\nfile = /dev/zero\n"), NULL, 0,
                   &S, err, sizeof err),
        0);
    assert_int_equal(scene_particles_for(&S, &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "is a character device"));
}

/* A NUL byte in a value is an error (C strings would cut the value there), and a message
 * that quotes a bad line shows its control bytes escaped as cat -v does. */
static void nul_and_control_bytes(void **st) {
    (void)st;
    load_fails(PUT("n.scene", "[material]\nmu = 0.3\0 junk\n"), "n.scene:2:", "NUL byte");
    load_fails(PUT("e.scene", "[material]\nkn = \x1b[31mred\x7f\n"),
               "e.scene:2:", "'^[[31mred^?' is not a number");
    no_control_bytes(err);
    const char *sets[] = {"material.kn=\x1b]0;title\x07"};
    const char *path = PUT("ok.scene", "[scene]\nname = ok\n");
    assert_int_equal(scene_load(path, sets, 1, &S, err, sizeof err), -1);
    assert_non_null(strstr(err, "^[]0;title^G"));
    no_control_bytes(err);
    scene_particles p;
    assert_int_equal(scene_particles_load(PUT("c.csv", "x,y,r,vx,vy,omega\n0,\x1b[2J,1,0,0,0\n"),
                                          &p, err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "c.csv:2: column 2: '^[[2J' is not a number"));
    no_control_bytes(err);
    assert_int_equal(scene_particles_load(PUT("n.csv", "x,y,r,vx,vy,omega\n0,0,1e-3\0,0,0,0\n"), &p,
                                          err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "n.csv:2: a NUL byte"));
}

/* Counts are checked against what the file can hold before memory follows them. */
static void counts_checked_before_memory(void **st) {
    (void)st;
    scene_particles p;
    const char *path =
        PUT("big.data",
            "t\n\n200000000 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n\nAtoms # sphere\n\n"
            "1 1 0.1 1 0.5 0.5 0\n");
    assert_int_equal(scene_particles_load_lammps(path, &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "claims 200000000 atoms"));
    path = PUT("big2.data",
               "t\n\n20000000 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n\nAtoms # sphere\n\n"
               "1 1 0.1 1 0.5 0.5 0\n");
    assert_int_equal(scene_particles_load_lammps(path, &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "claims 20000000 atoms"));
    assert_non_null(strstr(err, "too small"));
    path = PUT("huge.data",
               "t\n\n9223372036854775807 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n\nAtoms # sphere\n\n");
    assert_int_equal(scene_particles_load_lammps(path, &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "atoms"));
    path =
        PUT("ovf.data",
            "t\n\n99999999999999999999999 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n\nAtoms # sphere\n\n");
    assert_int_equal(scene_particles_load_lammps(path, &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "ovf.data:3:"));
}

/* Numbers that are not finite, or that make a mass or the step infinite, are refused where
 * they are read; so are extra columns. */
static void bad_numbers_named_by_line(void **st) {
    (void)st;
    scene_particles p;
    assert_int_equal(
        scene_particles_load(PUT("r.csv", "x,y,r,vx,vy,omega\n0,0,1e-3,0,0,0\n0,1,1e300,0,0,0\n"),
                             &p, err, sizeof err),
        -1);
    assert_non_null(strstr(err, "r.csv:3: radius r = 1e+300 m is outside"));
    assert_int_equal(scene_particles_load(PUT("x.csv", "x,y,r,vx,vy,omega\n0,0,1e-3,0,0,0,7\n"), &p,
                                          err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "x.csv:2: more than the header's 6 columns"));
    assert_int_equal(scene_particles_load(
                         PUT("nan.csv", "x,y,r,vx,vy,omega\n0,0,1e-3,0,0,0\n\n0,nan,1e-3,0,0,0\n"),
                         &p, err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "nan.csv:4: column 2: 'nan' is not a number"));
    const char *lmp = "t\n\n2 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n-0.5 0.5 zlo "
                      "zhi\n\nAtoms # sphere\n\n"
                      "1 1 0.1 1 0.5 0.5 0\n2 1 0.1 1 %s 0.2 0\n";
    const char *vals[] = {"nan", "inf", "-inf", "NAN"};
    for (size_t i = 0; i < sizeof vals / sizeof vals[0]; i++) {
        char text[512];
        int n = snprintf(text, sizeof text, lmp, vals[i]);
        assert_int_equal(
            scene_particles_load_lammps(put("n.data", text, (size_t)n), &p, err, sizeof err), -1);
        if (!strstr(err, "n.data:12: column 5 is not a finite number")) {
            print_error("%s: '%s'\n", vals[i], err);
            fail();
        }
    }
    char text[512];
    int n = snprintf(text, sizeof text, lmp, "0.7");
    assert_int_equal(
        scene_particles_load_lammps(put("ok.data", text, (size_t)n), &p, err, sizeof err), 0);
    assert_int_equal(p.n, 2);
    assert_close(p.x[1], 0.7, 0);
    scene_particles_free(&p);
    n = snprintf(
        text, sizeof text,
        "t\n\n1 atoms\nnan 1 xlo xhi\n0 1 ylo yhi\n\nAtoms # sphere\n\n1 1 0.1 1 0.5 0.5 0\n");
    assert_int_equal(
        scene_particles_load_lammps(put("b.data", text, (size_t)n), &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "b.data:4:"));
}

/* A line over 1023 characters is refused at its own line, not the next one. */
static void long_line_at_its_line(void **st) {
    (void)st;
    char text[4096];
    int n = snprintf(text, sizeof text, "x,y,r,vx,vy,omega\n0,0,1e-3,0,0,0\n0,0,1e-3,0,0,0");
    for (int i = 0; i < 1100; i++) text[n++] = ' ';
    n += snprintf(text + n, sizeof text - (size_t)n, "\n1,0,1e-3,0,0,0\n");
    scene_particles p;
    assert_int_equal(scene_particles_load(put("l.csv", text, (size_t)n), &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "l.csv:3: line too long"));
}

/* A particle 5e6 m from the others: the cell grid adapts (wider cells), no overflow. */
static void far_particle_grid(void **st) {
    (void)st;
    PUT("far.csv", "x,y,r,vx,vy,omega\n0,0,1e-3,0,0,0\n2.5e-3,0,1e-3,0,0,0\n5e6,0,1e-3,0,0,0\n-5e6,"
                   "-5e6,1e-3,0,0,0\n");
    const char *path = PUT(
        "far.scene", "[scene]\ntype = free\n[particles]\nfile = far.csv\n[run]\nduration = 1e-4\n");
    assert_int_equal(scene_load(path, NULL, 0, &S, err, sizeof err), 0);
    dem_timestep_info ti;
    dem_world *w = scene_free_world_load(&S, 0, &ti, err, sizeof err);
    assert_non_null(w);
    assert_int_equal(dem_world_setup(w), DEM_OK);
    for (int k = 0; k < 10; k++) assert_int_equal(dem_world_step(w), DEM_OK);
    dem_world_destroy(w);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(header_after_skipped_bytes), cmocka_unit_test(integers_fit_their_type),
        cmocka_unit_test(only_regular_files),         cmocka_unit_test(nul_and_control_bytes),
        cmocka_unit_test(counts_checked_before_memory), cmocka_unit_test(bad_numbers_named_by_line),
        cmocka_unit_test(long_line_at_its_line),      cmocka_unit_test(far_particle_grid),
    };
    return cmocka_run_group_tests_name("hardening: untrusted input", tests, setup, teardown);
}
