/* app_main.c - the command line of regolith. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "app_study.h" /* regolith chart */
#include "app_sweep.h" /* regolith sweep */
#include "scene.h"

static const char usage[] =
    "regolith - grain-by-grain simulation of lunar and terrestrial soil (2D DEM, Jiang et al. 2013)\n"
    "\n"
    "usage:\n"
    "  regolith run SCENE [options]     run a scene: curves, summary and frames into the output folder\n"
    "  regolith check SCENE [options]   validate a scene and print what it implies, without running it\n"
    "  regolith chart [--quick] [-o DIR]  the speed-accuracy study: frames/study/*.csv, *.png\n"
    "  regolith sweep SCENE [--quick] [-o DIR]  a parameter study (scenes/paper_study.scene; sweep --help)\n"
    "  regolith --help                  this text\n"
    "\n"
    "options:\n"
    "  -o DIR                 output folder (default frames/<scene name>)\n"
    "  --set SECTION.KEY=VAL  override a key of the scene; repeated sections by number: wall.2.mu=0.3\n"
    "  --quiet                no progress line and no summary table\n"
    "  --no-render            no frames, even if the scene has a [render] section\n"
    "  --unsafe               allow [run] dt_safety above 1 (stability studies)\n"
    "  --threads N            threads per simulated world (default: the scene's [run] threads)\n"
    "\n"
    "Outputs: history.csv and summary.json (biaxial), trajectory.csv, final_particles.csv and\n"
    "summary.json (free), frame_NNNNN.png when the scene has a [render] section. Every file is\n"
    "written whole or not at all: an interrupted run leaves earlier results in place.\n"
    "See docs/model.md (the model), docs/scenes.md (every scene key) and docs/outputs.md.\n";

static void on_sigint(int sig) {
    (void)sig;
    app_interrupted = 1;
}

int main(int argc, char **argv) {
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        fputs(usage, argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "chart")) return app_study_main(argc - 1, argv + 1); /* app_study.c */
    if (!strcmp(cmd, "sweep")) return app_sweep_main(argc - 1, argv + 1); /* app_sweep.c */
    if (strcmp(cmd, "run") && strcmp(cmd, "check")) {
        fprintf(stderr, "regolith: unknown command '%s' (try: regolith --help)\n", cmd);
        return 2;
    }
    app_options o;
    memset(&o, 0, sizeof o);
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-o")) {
            if (++i >= argc) {
                fprintf(stderr, "regolith: -o needs a folder\n");
                return 2;
            }
            o.out_dir = argv[i];
        } else if (!strcmp(a, "--set")) {
            if (++i >= argc) {
                fprintf(stderr, "regolith: --set needs section.key=value\n");
                return 2;
            }
            if (o.n_sets >= 256) {
                fprintf(stderr, "regolith: at most 256 --set overrides\n");
                return 2;
            }
            o.sets[o.n_sets++] = argv[i];
        } else if (!strncmp(a, "--set=", 6)) {
            if (o.n_sets < 256) o.sets[o.n_sets++] = a + 6;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            o.quiet = 1;
        } else if (!strcmp(a, "--unsafe")) {
            o.unsafe = 1;
        } else if (!strcmp(a, "--no-render")) {
            o.no_render = 1;
        } else if (!strcmp(a, "--threads")) {
            char *end;
            if (++i >= argc || (o.threads = (int)strtol(argv[i], &end, 10)) < 1 || *end || o.threads > 64) {
                fprintf(stderr, "regolith: --threads needs a number from 1 to 64\n");
                return 2;
            }
        } else if (a[0] == '-') {
            fprintf(stderr, "regolith: unknown option '%s' (try: regolith --help)\n", a);
            return 2;
        } else if (!o.scene_path) {
            o.scene_path = a;
        } else {
            fprintf(stderr, "regolith: one scene at a time ('%s' and '%s')\n", o.scene_path, a);
            return 2;
        }
    }
    if (!o.scene_path) {
        fprintf(stderr, "regolith: %s needs a scene file (try: regolith --help)\n", cmd);
        return 2;
    }
    static scene s; /* large; not on the stack */
    char err[2048];
    if (scene_load(o.scene_path, o.sets, o.n_sets, &s, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        return 1;
    }
    if (!strcmp(cmd, "check")) return app_check(&o, &s);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    return app_run(&o, &s);
}
