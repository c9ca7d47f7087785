/* app_strength.c - `regolith strength SCENE`: the strength of the scene's bed material in each
 * of its environments, by direct shear at the scene's own stresses (src/core/strength.h,
 * docs/strength.md), printed as a table and written to DIR/strength.json and strength.csv;
 * each environment's measurement is cached (frames/strength/cache/ by default). */
#include <cJSON.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "app_strength.h"
#include "io_atomic.h"
#include "scene.h"
#include "strength.h"

static const char usage[] =
    "Usage: regolith strength SCENE [OPTION]...\n"
    "Measure the strength (cohesion c, friction angle phi) of the scene's [bed] material by "
    "direct\n"
    "shear: a split box of the scene's own grains, deposited as the scene deposits its bed, "
    "sheared\n"
    "at three or more normal stresses, tau = c + sigma_n tan(phi) fitted with standard errors. "
    "Each\n"
    "environment of [scene] compare is measured (or read from the cache).\n"
    "\n"
    "  -s, --set=SECTION.KEY=VALUE  override a key of the scene (at most 256)\n"
    "      --env=E            measure environment E (earth, moon, moon_no_vdw, earth_vdw); repeat "
    "for\n"
    "                         several (default: the scene's compare, else its own environment)\n"
    "      --stress=\"S1 S2 S3\"  normal stresses on the shear plane (Pa), at least 3 (default: "
    "gamma H\n"
    "                         x 0.1, 0.4, 1 with H the bed's height, or --height)\n"
    "      --height=H         the height of interest for the default stresses (m)\n"
    "  -o, --output=DIR       where strength.json, strength.csv and curves.csv go\n"
    "                         (default frames/strength/<scene name>)\n"
    "      --cache=DIR        the cache folder (default frames/strength/cache; \"\" for none)\n"
    "      --quick            a box half as wide sheared 2.5 times faster (a preview; its own "
    "cache)\n"
    "      --strict           refuse when the box's void ratio differs from the bed's by over "
    "0.01\n"
    "      --no-chart         no strength.png (the renderer plugin is not loaded)\n"
    "      --frames           the gallery card: the test at the last stress of each environment\n"
    "                         drawn side by side as it shears (the scene's [render]) into DIR,\n"
    "                         with poster.png; the tests run (the cache is not read)\n"
    "      --movie            with --frames: DIR/movie.mp4 too\n"
    "  -j, --threads=N        threads per test (default 1; the tests run one per core)\n"
    "      --jobs=N           tests at once (default: one per core; validate's runs: 1)\n"
    "      --block=K          cut the sample from the K-th of the blocks side by side along the\n"
    "                         bed's floor, from the left (replicates to pool; default: the\n"
    "                         middle of the bed, from its floor up)\n"
    "      --inertial=I       shear at the band's inertial number I (default 2.5e-4, quick\n"
    "                         5e-4; quasi-static below 1e-3)\n"
    "  -q, --quiet            no progress lines\n"
    "  -h, --help             this text\n";

typedef struct {
    const char *scene_path, *out_dir, *cache_dir;
    const char *sets[256];
    int n_sets;
    const char *envs[8];
    int n_envs;
    double stress[STRENGTH_MAX_POINTS];
    int n_stress;
    int no_chart, frames, movie;
    strength_options so;
} strength_args;

static int parse_stress(const char *v, strength_args *a) {
    char *end;
    const char *p = v;
    a->n_stress = 0;
    for (;;) {
        while (*p == ' ' || *p == ',') p++;
        if (!*p) break;
        if (a->n_stress == STRENGTH_MAX_POINTS) {
            fprintf(stderr, "regolith: strength: --stress: at most %d stresses\n",
                    STRENGTH_MAX_POINTS);
            return -1;
        }
        double s = strtod(p, &end);
        if (end == p || !isfinite(s)) {
            fprintf(stderr, "regolith: strength: --stress '%s': '%s' is not a number\n", v, p);
            return -1;
        }
        if (!(s > 0)) {
            fprintf(stderr, "regolith: strength: --stress '%s': %g Pa is not above 0\n", v, s);
            return -1;
        }
        a->stress[a->n_stress++] = s;
        p = end;
    }
    if (a->n_stress < 3) {
        fprintf(stderr,
                "regolith: strength: --stress '%s': %d stresses; the fit's standard errors need "
                "at least 3\n",
                v, a->n_stress);
        return -1;
    }
    return 0;
}

/* 0, 1 (help printed), -1 (bad usage, said). */
/* --NAME N, a whole number from 1 to hi, into *out; -1 with a message naming the option. */
static int int_option(const char *name, const char *v, int hi, int *out) {
    char *end;
    const long x = strtol(v, &end, 10);
    if (end == v || *end || x < 1 || x > hi)
        return fprintf(stderr, "regolith: strength: --%s '%s': expected 1 to %d\n", name, v, hi),
               -1;
    *out = (int)x;
    return 0;
}

static int parse(int argc, char **argv, strength_args *a) {
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'},     {"env", required_argument, 0, 'e'},
        {"stress", required_argument, 0, 'S'},  {"height", required_argument, 0, 'H'},
        {"output", required_argument, 0, 'o'},  {"cache", required_argument, 0, 'c'},
        {"quick", no_argument, 0, 'Q'},         {"strict", no_argument, 0, 'X'},
        {"threads", required_argument, 0, 'j'}, {"jobs", required_argument, 0, 'J'},
        {"block", required_argument, 0, 'B'},   {"inertial", required_argument, 0, 'I'},
        {"quiet", no_argument, 0, 'q'},         {"no-chart", no_argument, 0, 'N'},
        {"frames", no_argument, 0, 'F'},        {"movie", no_argument, 0, 'M'},
        {"help", no_argument, 0, 'h'},          {0, 0, 0, 0}};
    optind = 1;
    opterr = 0;
    int c;
    char *end;
    while ((c = getopt_long(argc, argv, ":s:o:j:qh", opts, NULL)) != -1) {
        switch (c) {
        case 's':
            if (a->n_sets == 256)
                return fprintf(stderr, "regolith: strength: too many --set\n"), -1;
            a->sets[a->n_sets++] = optarg;
            break;
        case 'e':
            if (a->n_envs == 8) return fprintf(stderr, "regolith: strength: too many --env\n"), -1;
            a->envs[a->n_envs++] = optarg;
            break;
        case 'S':
            if (parse_stress(optarg, a)) return -1;
            break;
        case 'H':
            a->so.height = strtod(optarg, &end);
            if (*end || !(a->so.height > 0) || !isfinite(a->so.height))
                return fprintf(stderr,
                               "regolith: strength: --height '%s': expected metres above 0\n",
                               optarg),
                       -1;
            break;
        case 'o': a->out_dir = optarg; break;
        case 'c': a->cache_dir = optarg; break;
        case 'Q': a->so.quick = 1; break;
        case 'X': a->so.strict = 1; break;
        case 'N': a->no_chart = 1; break;
        case 'F': a->frames = 1; break;
        case 'M': a->movie = 1; break;
        case 'j':
            if (int_option("threads", optarg, 64, &a->so.threads)) return -1;
            break;
        case 'J':
            if (int_option("jobs", optarg, 256, &a->so.jobs)) return -1;
            break;
        case 'B':
            if (int_option("block", optarg, 1000, &a->so.block)) return -1;
            break;
        case 'I':
            a->so.inertial = strtod(optarg, &end);
            if (*end || !(a->so.inertial >= 1e-6 && a->so.inertial <= 1e-1))
                return fprintf(stderr,
                               "regolith: strength: --inertial '%s': expected 1e-6 to 0.1\n",
                               optarg),
                       -1;
            break;
        case 'q': a->so.quiet = 1; break;
        case 'h': fputs(usage, stdout); return 1;
        case ':':
            return fprintf(stderr, "regolith: strength: %s needs a value\n", argv[optind - 1]), -1;
        default:
            return fprintf(stderr,
                           "regolith: strength: unknown option '%s' (try: regolith strength "
                           "--help)\n",
                           argv[optind - 1]),
                   -1;
        }
    }
    if (optind != argc - 1)
        return fprintf(stderr, "regolith: strength needs one scene file (try: regolith strength "
                               "--help)\n"),
               -1;
    a->scene_path = argv[optind];
    return 0;
}

static void print_result(const strength_result *r) {
    printf(
        "\n%s (%s%s%s): box %.0f mm x %.0f mm, %d grains; void ratio %.3f (the scene's bed %.3f)\n",
        r->env, r->method, r->quick ? ", quick" : "", r->from_cache ? ", from the cache" : "",
        1e3 * r->box_width, 1e3 * r->box_height, r->grains, r->void_ratio, r->bed_void_ratio);
    if (r->block > 0)
        printf("  block %d of the bed's %d: cut %.0f mm from its left side, %.0f mm above its "
               "floor\n",
               r->block, r->blocks, 1e3 * r->block_x, 1e3 * r->block_y);
    printf("  the sample's void ratio as %s: %.3f%s\n",
           strcmp(r->sample, "deposited in the box") ? "cut" : "deposited", r->placed_void_ratio,
           isnan(r->p[0].compacted_from)
               ? ""
               : "; compacted in the box under the lid to the bed's (column e, from e0)");
    printf("  %10s %10s %10s %10s %10s %10s %7s %7s %9s\n", "target Pa", "lid Pa", "sigma_n Pa",
           "tau_peak", "tau_resid", "frame's", "e", "e0", "I");
    for (int i = 0; i < r->n; i++)
        printf("  %10.1f %10.1f %10.1f %10.1f %10.1f %10.1f %7.3f %7.3f %9.1e\n",
               r->p[i].sigma_target, r->p[i].sigma_lid, r->p[i].sigma_n, r->p[i].tau_peak,
               r->p[i].tau_residual, r->p[i].tau_frame_peak, r->p[i].void_ratio,
               r->p[i].compacted_from, r->p[i].inertial_number);
    printf("  c = %.1f +- %.1f Pa, phi = %.1f +- %.1f deg; rho_bulk = %.0f kg/m^3, gamma = %.0f "
           "N/m^3; Rankine H_c = (4c/gamma) tan(45+phi/2) = %.3g m (an indication)\n",
           r->cohesion, r->cohesion_se, r->friction_angle, r->friction_angle_se, r->bulk_density,
           r->gamma, r->critical_height);
    if (r->warning[0]) printf("  warning: %s\n", r->warning);
}

static int write_outputs(const char *dir, const strength_result *r, int n, char *err,
                         size_t errlen) {
    if (io_mkdirs(dir, err, errlen)) return -1;
    char path[1200];
    snprintf(path, sizeof path, "%s/strength.csv", dir);
    io_file f;
    if (io_open(&f, path, err, errlen)) return -1;
    fprintf(f.fp, "env,sigma_target,sigma_n,sigma_lid,tau_peak,tau_frame_peak,tau_residual,void_"
                  "ratio,peak_displacement,"
                  "inertial_number,cohesion,cohesion_se,friction_angle,friction_angle_se,"
                  "bulk_density,gamma,bed_void_ratio,critical_height\n");
    for (int k = 0; k < n; k++)
        for (int i = 0; i < r[k].n; i++) {
            const strength_point *p = &r[k].p[i];
            fprintf(f.fp,
                    "%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6f,%.6g,%.4g,%.9g,%.4g,%.6g,%.4g,%.6g,%.6g,"
                    "%.6f,%.6g\n",
                    r[k].env, p->sigma_target, p->sigma_n, p->sigma_lid, p->tau_peak,
                    p->tau_frame_peak, p->tau_residual, p->void_ratio, p->peak_displacement,
                    p->inertial_number, r[k].cohesion, r[k].cohesion_se, r[k].friction_angle,
                    r[k].friction_angle_se, r[k].bulk_density, r[k].gamma, r[k].bed_void_ratio,
                    r[k].critical_height);
        }
    if (io_commit(&f, err, errlen)) return -1;
    cJSON *root = cJSON_CreateObject(), *envs = cJSON_AddArrayToObject(root, "environments");
    cJSON_AddStringToObject(root, "method", "shear_box");
    for (int k = 0; k < n; k++) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "env", r[k].env);
        cJSON_AddStringToObject(e, "key", r[k].key);
        cJSON_AddBoolToObject(e, "from_cache", r[k].from_cache);
        cJSON_AddBoolToObject(e, "quick", r[k].quick);
        cJSON_AddNumberToObject(e, "cohesion", r[k].cohesion);
        cJSON_AddNumberToObject(e, "cohesion_se", r[k].cohesion_se);
        cJSON_AddNumberToObject(e, "friction_angle", r[k].friction_angle);
        cJSON_AddNumberToObject(e, "friction_angle_se", r[k].friction_angle_se);
        cJSON_AddNumberToObject(e, "void_ratio", r[k].void_ratio);
        cJSON_AddNumberToObject(e, "bed_void_ratio", r[k].bed_void_ratio);
        cJSON_AddNumberToObject(e, "placed_void_ratio", r[k].placed_void_ratio);
        cJSON_AddNumberToObject(e, "bulk_density", r[k].bulk_density);
        cJSON_AddNumberToObject(e, "gamma", r[k].gamma);
        cJSON_AddNumberToObject(e, "critical_height", r[k].critical_height);
        cJSON_AddNumberToObject(e, "weight_stress", r[k].weight_stress);
        cJSON_AddNumberToObject(e, "box_width", r[k].box_width);
        cJSON_AddNumberToObject(e, "box_height", r[k].box_height);
        cJSON_AddNumberToObject(e, "grains", r[k].grains);
        cJSON_AddNumberToObject(e, "block", r[k].block);
        cJSON_AddNumberToObject(e, "blocks", r[k].blocks);
        cJSON_AddNumberToObject(e, "block_x", r[k].block_x);
        cJSON_AddNumberToObject(e, "block_y", r[k].block_y);
        cJSON_AddStringToObject(e, "warning", r[k].warning);
        cJSON *pts = cJSON_AddArrayToObject(e, "points");
        for (int i = 0; i < r[k].n; i++) {
            cJSON *p = cJSON_CreateObject();
            cJSON_AddNumberToObject(p, "sigma_target", r[k].p[i].sigma_target);
            cJSON_AddNumberToObject(p, "sigma_n", r[k].p[i].sigma_n);
            cJSON_AddNumberToObject(p, "tau_frame_peak", r[k].p[i].tau_frame_peak);
            cJSON_AddNumberToObject(p, "tau_peak", r[k].p[i].tau_peak);
            cJSON_AddNumberToObject(p, "tau_residual", r[k].p[i].tau_residual);
            cJSON_AddNumberToObject(p, "void_ratio", r[k].p[i].void_ratio);
            cJSON_AddNumberToObject(p, "compacted_from", r[k].p[i].compacted_from);
            cJSON_AddNumberToObject(p, "inertial_number", r[k].p[i].inertial_number);
            cJSON_AddNumberToObject(p, "peak_displacement", r[k].p[i].peak_displacement);
            cJSON_AddItemToArray(pts, p);
        }
        cJSON_AddItemToArray(envs, e);
    }
    snprintf(path, sizeof path, "%s/strength.json", dir);
    return io_write_json(path, root, err, errlen);
}

int app_strength_main(int argc, char **argv) {
    strength_args a;
    memset(&a, 0, sizeof a);
    strength_options_default(&a.so);
    a.cache_dir = "frames/strength/cache";
    const int p = parse(argc, argv, &a);
    if (p) return p > 0 ? APP_EXIT_OK : APP_EXIT_USAGE;
    static scene s;
    char err[2048];
    if (scene_load(a.scene_path, a.sets, a.n_sets, &s, err, sizeof err))
        return fprintf(stderr, "regolith: %s\n", err), APP_EXIT_USAGE;
    if (!s.bed.on)
        return fprintf(stderr,
                       "regolith: strength: %s has no [bed]: the command measures the "
                       "material of a scene's bed, made as the scene makes it\n",
                       a.scene_path),
               APP_EXIT_USAGE;
    if (a.n_envs == 0)
        for (int k = 0; k < s.n_compare; k++) a.envs[a.n_envs++] = s.compare[k];
    if (a.n_envs == 0) a.envs[a.n_envs++] = "";
    char dir[1100];
    snprintf(dir, sizeof dir, "%s", a.out_dir ? a.out_dir : "");
    if (!a.out_dir) snprintf(dir, sizeof dir, "frames/strength/%s", s.name);
    a.so.cache_dir = a.cache_dir;
    app_strength_card *card = NULL;
    if (a.frames) {
        if (io_mkdirs(dir, err, sizeof err) ||
            !(card = app_strength_card_create(&s, a.envs, a.n_envs, dir, err, sizeof err)))
            return fprintf(stderr, "regolith: strength: %s\n", err), APP_EXIT_USAGE;
        a.so.cache_dir = NULL; /* the frames are of tests that run */
        a.so.observe_point = (a.n_stress ? a.n_stress : 3) - 1;
    }
    strength_result *r = calloc((size_t)a.n_envs, sizeof *r);
    if (!r) return fprintf(stderr, "regolith: out of memory\n"), APP_EXIT_FAILED;
    int rc = APP_EXIT_OK;
    for (int k = 0; k < a.n_envs && rc == APP_EXIT_OK; k++) {
        if (card) app_strength_card_watch(card, k, &a.so);
        char curves[1300];
        snprintf(curves, sizeof curves, "%s/curves_%s.csv", dir, *a.envs[k] ? a.envs[k] : s.preset);
        if (io_mkdirs(dir, err, sizeof err)) {
            fprintf(stderr, "regolith: %s\n", err);
            rc = APP_EXIT_FAILED;
            break;
        }
        a.so.curves_csv = curves;
        if (strength_measure_opt(&s, a.envs[k], a.n_stress ? a.stress : NULL, a.n_stress, &a.so,
                                 &r[k], err, sizeof err)) {
            fprintf(stderr, "regolith: strength: %s\n", err);
            /* what the input asks for that cannot be done is bad input, a run that fails is not */
            rc = r[k].input_error ? APP_EXIT_USAGE : APP_EXIT_FAILED;
            break;
        }
        if (r[k].from_cache && !a.so.quiet)
            fprintf(stderr, "strength: %s: read from the cache (%s/%s.json), nothing run\n",
                    r[k].env, a.cache_dir, r[k].key);
        print_result(&r[k]);
    }
    if (rc == APP_EXIT_OK && write_outputs(dir, r, a.n_envs, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        rc = APP_EXIT_FAILED;
    }
    if (rc == APP_EXIT_OK && app_strength_checks(r, a.n_envs, dir, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        rc = APP_EXIT_FAILED;
    }
    if (card && app_strength_card_finish(card, r, a.n_envs, rc == APP_EXIT_OK, a.movie,
                                         a.so.quiet, err, sizeof err)) {
        fprintf(stderr, "regolith: strength: the frames: %s\n", err);
        rc = APP_EXIT_FAILED;
    }
    if (rc == APP_EXIT_OK && !a.no_chart && app_strength_chart(r, a.n_envs, dir, err, sizeof err)) {
        fprintf(stderr, "regolith: strength: the chart: %s\n", err);
        rc = APP_EXIT_FAILED;
    }
    if (rc == APP_EXIT_OK)
        printf("\nwritten: %s/strength.json, strength.csv, curves_*.csv, checks.json%s\n", dir,
               a.no_chart ? "" : ", strength.png");
    free(r);
    return rc;
}
