/* io_vtk.c - see io_vtk.h.
 *
 * The VTK XML file format ("VTK File Formats", VTK User's Guide; kitware's vtk.org/documents):
 * a <VTKFile type="PolyData" header_type="UInt64"> whose DataArray elements say
 * format="appended" offset="k"; the bytes follow "<AppendedData encoding="raw">" and an
 * underscore, and at offset k (counted from the byte after the underscore) each array is a
 * UInt64 byte count followed by that many bytes, in the byte order the root element names.
 * A PolyData piece's cells are given by "connectivity" (point indices of all cells, one after
 * the other) and "offsets" (the end of each cell in connectivity). Cell data of a piece with
 * only vertices (or only lines) is one value per vertex (line).
 *
 * Particles are written in id order (not slot order, which the neighbour rebuilds permute),
 * so row k of a .vtp is particle k of trajectory.csv and final_particles.csv. */
#include "io_vtk.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem_diag.h"
#include "dem_world_impl.h"
#include "io_atomic.h"

struct io_vtk {
    char dir[1024];
    char name[128];
    char env_name[32];
    int env_id;
    int n_steps, cap_steps;
    long *step;
    double *time;
    double *theta_prev;     /* by id: theta at the previous step of the series */
    int n_prev;
};

/* --- one .vtp file ----------------------------------------------------------------------- */

enum { SEC_FIELD, SEC_POINT, SEC_CELL, SEC_POINTS, SEC_CELLS, SEC_N };

typedef struct {
    int sec;
    const char *name;       /* NULL: unnamed (the Points array) */
    const char *type;       /* Float64, Int64, Int32, UInt8 */
    int ncomp;
    size_t count;           /* tuples */
    size_t elsize;          /* bytes per component */
    const void *data;
} vtk_array;

static const char *byte_order(void) {
    const uint16_t one = 1;
    unsigned char c;
    memcpy(&c, &one, 1);
    return c ? "LittleEndian" : "BigEndian";
}

/* The XML of one array, with its appended offset. */
static void array_xml(FILE *fp, const vtk_array *a, uint64_t offset) {
    fprintf(fp, "      <DataArray type=\"%s\"", a->type);
    if (a->name) fprintf(fp, " Name=\"%s\"", a->name);
    if (a->ncomp != 1) fprintf(fp, " NumberOfComponents=\"%d\"", a->ncomp);
    if (a->sec == SEC_FIELD) fprintf(fp, " NumberOfTuples=\"%zu\"", a->count);
    fprintf(fp, " format=\"appended\" offset=\"%llu\"/>\n", (unsigned long long)offset);
}

static uint64_t array_bytes(const vtk_array *a) {
    return (uint64_t)a->count * (uint64_t)a->ncomp * a->elsize;
}

/* Write a PolyData file of npoints points and ncells cells of one kind ("Verts" or "Lines")
 * from the arrays (any order; grouped here by section). */
static int write_vtp(const char *path, size_t npoints, size_t ncells, const char *kind,
                     const vtk_array *arr, int narr, char *err, size_t errlen) {
    io_file f;
    if (io_open(&f, path, err, errlen)) return -1;
    FILE *fp = f.fp;
    static const char *const open_tag[SEC_N] = {"    <FieldData>\n", "      <PointData>\n",
                                                "      <CellData>\n", "      <Points>\n", NULL};
    static const char *const close_tag[SEC_N] = {"    </FieldData>\n", "      </PointData>\n",
                                                 "      </CellData>\n", "      </Points>\n", NULL};
    fprintf(fp,
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"%s\" "
            "header_type=\"UInt64\">\n  <PolyData>\n",
            byte_order());
    uint64_t offset = 0;
    int order[64], n_order = 0;
    for (int sec = 0; sec < SEC_N; sec++) {
        if (sec == SEC_POINT) /* the piece holds every section after the field data */
            fprintf(fp,
                    "    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"%zu\" NumberOfLines=\"%zu\" "
                    "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
                    npoints, strcmp(kind, "Verts") ? (size_t)0 : ncells,
                    strcmp(kind, "Lines") ? (size_t)0 : ncells);
        int any = 0;
        for (int k = 0; k < narr; k++) any |= arr[k].sec == sec;
        if (!any) continue;
        if (sec == SEC_CELLS)
            fprintf(fp, "      <%s>\n", kind);
        else
            fputs(open_tag[sec], fp);
        for (int k = 0; k < narr; k++) {
            if (arr[k].sec != sec) continue;
            array_xml(fp, &arr[k], offset);
            offset += 8 + array_bytes(&arr[k]);
            order[n_order++] = k;
        }
        if (sec == SEC_CELLS)
            fprintf(fp, "      </%s>\n", kind);
        else
            fputs(close_tag[sec], fp);
    }
    fputs("    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _", fp);
    for (int q = 0; q < n_order; q++) {
        const vtk_array *a = &arr[order[q]];
        const uint64_t nb = array_bytes(a);
        fwrite(&nb, sizeof nb, 1, fp);
        if (nb) fwrite(a->data, 1, (size_t)nb, fp);
    }
    fputs("\n  </AppendedData>\n</VTKFile>\n", fp);
    return io_commit(&f, err, errlen);
}

/* --- the three parts ---------------------------------------------------------------------- */

typedef struct {
    double time;
    int64_t step;
} vtk_stamp;

static void field_arrays(vtk_array *a, const vtk_stamp *st) {
    a[0] = (vtk_array){SEC_FIELD, "TimeValue", "Float64", 1, 1, 8, &st->time};
    a[1] = (vtk_array){SEC_FIELD, "step", "Int64", 1, 1, 8, &st->step};
}

/* 0..n-1 and 1..n (vertices) or 0..2n-1 and 2, 4, .. 2n (lines): per cell. */
static int64_t *cell_index(size_t n, int per, int64_t **offs) {
    int64_t *c = malloc((n * per + 1) * sizeof *c), *o = malloc((n + 1) * sizeof *o);
    if (!c || !o) {
        free(c);
        free(o);
        return NULL;
    }
    for (size_t k = 0; k < n * per; k++) c[k] = (int64_t)k;
    for (size_t k = 0; k < n; k++) o[k] = (int64_t)((k + 1) * per);
    *offs = o;
    return c;
}

static int write_particles(io_vtk *v, const dem_world *w, const vtk_stamp *st, const char *path,
                           char *err, size_t errlen) {
    const size_t n = (size_t)w->n;
    double *pts = malloc((3 * n + 1) * sizeof *pts), *vel = malloc((3 * n + 1) * sizeof *vel);
    double *rad = malloc((n + 1) * sizeof *rad), *spin = malloc((n + 1) * sizeof *spin);
    double *rot = malloc((n + 1) * sizeof *rot), *inc = malloc((n + 1) * sizeof *inc);
    int32_t *id = malloc((n + 1) * sizeof *id), *env = malloc((n + 1) * sizeof *env);
    int *slot = malloc((n + 1) * sizeof *slot);
    int64_t *offs = NULL, *conn = cell_index(n, 1, &offs);
    int rc = -1;
    if (!pts || !vel || !rad || !spin || !rot || !inc || !id || !env || !slot || !conn) {
        snprintf(err, errlen, "%s: out of memory for %zu particles", path, n);
        goto out;
    }
    if (v->n_prev != w->n) { /* a new series, or the particle count changed: increments from 0 */
        double *t = realloc(v->theta_prev, (n + 1) * sizeof *t);
        if (!t) {
            snprintf(err, errlen, "%s: out of memory", path);
            goto out;
        }
        v->theta_prev = t;
        for (size_t k = 0; k < n; k++) t[k] = 0.0;
        v->n_prev = w->n;
    }
    for (size_t i = 0; i < n; i++) slot[i] = -1;
    for (int i = 0; i < w->n; i++)
        if (w->id[i] >= 0 && (size_t)w->id[i] < n) slot[w->id[i]] = i;
    for (size_t k = 0; k < n; k++) {
        const int i = slot[k];
        if (i < 0) {
            snprintf(err, errlen, "%s: particle ids are not 0..%zu", path, n - 1);
            goto out;
        }
        const dem_body *b = &w->b[i];
        pts[3 * k] = b->x;
        pts[3 * k + 1] = b->y;
        pts[3 * k + 2] = 0.0;
        vel[3 * k] = b->vx;
        vel[3 * k + 1] = b->vy;
        vel[3 * k + 2] = 0.0;
        rad[k] = b->r;
        spin[k] = b->w;
        rot[k] = w->theta[i];
        inc[k] = w->theta[i] - v->theta_prev[k];
        v->theta_prev[k] = w->theta[i];
        id[k] = (int32_t)k;
        env[k] = v->env_id;
    }
    vtk_array a[12];
    field_arrays(a, st);
    a[2] = (vtk_array){SEC_POINT, "radius", "Float64", 1, n, 8, rad};
    a[3] = (vtk_array){SEC_POINT, "velocity", "Float64", 3, n, 8, vel};
    a[4] = (vtk_array){SEC_POINT, "spin", "Float64", 1, n, 8, spin};
    a[5] = (vtk_array){SEC_POINT, "rotation", "Float64", 1, n, 8, rot};
    a[6] = (vtk_array){SEC_POINT, "rotation_increment", "Float64", 1, n, 8, inc};
    a[7] = (vtk_array){SEC_POINT, "id", "Int32", 1, n, 4, id};
    a[8] = (vtk_array){SEC_POINT, "environment", "Int32", 1, n, 4, env};
    a[9] = (vtk_array){SEC_POINTS, NULL, "Float64", 3, n, 8, pts};
    a[10] = (vtk_array){SEC_CELLS, "connectivity", "Int64", 1, n, 8, conn};
    a[11] = (vtk_array){SEC_CELLS, "offsets", "Int64", 1, n, 8, offs};
    rc = write_vtp(path, n, n, "Verts", a, 12, err, errlen);
out:
    free(pts);
    free(vel);
    free(rad);
    free(spin);
    free(rot);
    free(inc);
    free(id);
    free(env);
    free(slot);
    free(conn);
    free(offs);
    return rc;
}

/* Pairs within contact range (touching, or in the van der Waals gap) as lines from i's centre
 * to j's (its periodic image: the line never crosses the cell). */
static int write_contacts(const dem_world *w, const vtk_stamp *st, const char *path, char *err,
                          size_t errlen) {
    size_t m = 0;
    for (int i = 0; i < w->n; i++)
        for (int p = w->nb_start[i]; p < w->nb_start[i + 1]; p++) {
            double fn, bx, by;
            m += (size_t)dem_diag_pair(w, i, p, &fn, &bx, &by);
        }
    double *pts = malloc((6 * m + 1) * sizeof *pts), *fn_a = malloc((m + 1) * sizeof *fn_a);
    double *ft_a = malloc((m + 1) * sizeof *ft_a);
    unsigned char *ten = malloc(m + 1), *sl = malloc(m + 1), *touch = malloc(m + 1);
    int32_t *ids = malloc((2 * m + 1) * sizeof *ids);
    int64_t *offs = NULL, *conn = cell_index(m, 2, &offs);
    int rc = -1;
    if (!pts || !fn_a || !ft_a || !ten || !sl || !touch || !ids || !conn) {
        snprintf(err, errlen, "%s: out of memory for %zu contacts", path, m);
        goto out;
    }
    size_t c = 0;
    for (int i = 0; i < w->n; i++)
        for (int p = w->nb_start[i]; p < w->nb_start[i + 1]; p++) {
            double fn, bx, by;
            if (!dem_diag_pair(w, i, p, &fn, &bx, &by)) continue;
            const dem_nb *e = &w->nb[p];
            const dem_body *bi = &w->b[i];
            pts[6 * c] = bi->x;
            pts[6 * c + 1] = bi->y;
            pts[6 * c + 2] = 0.0;
            /* j's image: its own position shifted by whole cells (exactly j's without a cell) */
            const dem_body *bj = &w->b[e->j];
            pts[6 * c + 3] = w->cell.on ? bj->x + (double)(e->img % 3 - 1) * w->cell.lx : bj->x;
            pts[6 * c + 4] = w->cell.on ? bj->y + (double)(e->img / 3 - 1) * w->cell.ly : bj->y;
            pts[6 * c + 5] = 0.0;
            fn_a[c] = fn;
            ft_a[c] = e->ft;
            ten[c] = fn < 0.0;
            sl[c] = (e->flags & DEM_NB_SLIDING) != 0;
            touch[c] = sqrt(bx * bx + by * by) < bi->r + bj->r;
            ids[2 * c] = w->id[i];
            ids[2 * c + 1] = w->id[e->j];
            c++;
        }
    vtk_array a[11];
    field_arrays(a, st);
    a[2] = (vtk_array){SEC_CELL, "normal_force", "Float64", 1, m, 8, fn_a};
    a[3] = (vtk_array){SEC_CELL, "tangential_force", "Float64", 1, m, 8, ft_a};
    a[4] = (vtk_array){SEC_CELL, "vdw_tension", "UInt8", 1, m, 1, ten};
    a[5] = (vtk_array){SEC_CELL, "sliding", "UInt8", 1, m, 1, sl};
    a[6] = (vtk_array){SEC_CELL, "touching", "UInt8", 1, m, 1, touch};
    a[7] = (vtk_array){SEC_CELL, "particles", "Int32", 2, m, 4, ids};
    a[8] = (vtk_array){SEC_POINTS, NULL, "Float64", 3, 2 * m, 8, pts};
    a[9] = (vtk_array){SEC_CELLS, "connectivity", "Int64", 1, 2 * m, 8, conn};
    a[10] = (vtk_array){SEC_CELLS, "offsets", "Int64", 1, m, 8, offs};
    rc = write_vtp(path, 2 * m, m, "Lines", a, 11, err, errlen);
out:
    free(pts);
    free(fn_a);
    free(ft_a);
    free(ten);
    free(sl);
    free(touch);
    free(ids);
    free(conn);
    free(offs);
    return rc;
}

static int write_walls(const dem_world *w, const vtk_stamp *st, const char *path, char *err,
                       size_t errlen) {
    const size_t m = (size_t)w->n_walls;
    double *pts = malloc((6 * m + 1) * sizeof *pts), *vel = malloc((3 * m + 1) * sizeof *vel);
    double *force = malloc((3 * m + 1) * sizeof *force);
    int32_t *nc = malloc((m + 1) * sizeof *nc), *idx = malloc((m + 1) * sizeof *idx);
    int64_t *offs = NULL, *conn = cell_index(m, 2, &offs);
    int rc = -1;
    if (!pts || !vel || !force || !nc || !idx || !conn) {
        snprintf(err, errlen, "%s: out of memory", path);
        goto out;
    }
    for (size_t k = 0; k < m; k++) {
        const dem_wall *wl = &w->walls[k];
        const double p[6] = {wl->x1, wl->y1, 0.0, wl->x2, wl->y2, 0.0};
        memcpy(pts + 6 * k, p, sizeof p);
        vel[3 * k] = wl->vx;
        vel[3 * k + 1] = wl->vy;
        vel[3 * k + 2] = 0.0;
        force[3 * k] = wl->fx;
        force[3 * k + 1] = wl->fy;
        force[3 * k + 2] = 0.0;
        nc[k] = wl->n_contacts;
        idx[k] = (int32_t)k;
    }
    vtk_array a[9];
    field_arrays(a, st);
    a[2] = (vtk_array){SEC_CELL, "velocity", "Float64", 3, m, 8, vel};
    a[3] = (vtk_array){SEC_CELL, "force", "Float64", 3, m, 8, force};
    a[4] = (vtk_array){SEC_CELL, "contacts", "Int32", 1, m, 4, nc};
    a[5] = (vtk_array){SEC_CELL, "wall", "Int32", 1, m, 4, idx};
    a[6] = (vtk_array){SEC_POINTS, NULL, "Float64", 3, 2 * m, 8, pts};
    a[7] = (vtk_array){SEC_CELLS, "connectivity", "Int64", 1, 2 * m, 8, conn};
    a[8] = (vtk_array){SEC_CELLS, "offsets", "Int64", 1, m, 8, offs};
    rc = write_vtp(path, 2 * m, m, "Lines", a, 9, err, errlen);
out:
    free(pts);
    free(vel);
    free(force);
    free(nc);
    free(idx);
    free(conn);
    free(offs);
    return rc;
}

/* --- the series ---------------------------------------------------------------------------- */

static const char *const part_name[3] = {"particles", "contacts", "walls"};

static int write_collection(const io_vtk *v, char *err, size_t errlen) {
    char path[1200];
    snprintf(path, sizeof path, "%s/%s.pvd", v->dir, v->name);
    io_file f;
    if (io_open(&f, path, err, errlen)) return -1;
    fprintf(f.fp,
            "<?xml version=\"1.0\"?>\n<!-- regolith: environment %d (%s) -->\n"
            "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"%s\">\n  <Collection>\n",
            v->env_id, v->env_name, byte_order());
    for (int s = 0; s < v->n_steps; s++)
        for (int p = 0; p < 3; p++)
            fprintf(f.fp,
                    "    <DataSet timestep=\"%.17g\" group=\"\" part=\"%d\" name=\"%s\" "
                    "file=\"%s/%s_%09ld.vtp\"/>\n",
                    v->time[s], p, part_name[p], v->name, part_name[p], v->step[s]);
    fputs("  </Collection>\n</VTKFile>\n", f.fp);
    return io_commit(&f, err, errlen);
}

io_vtk *io_vtk_open(const char *dir, const char *name, int env_id, const char *env_name, char *err,
                    size_t errlen) {
    io_vtk *v = calloc(1, sizeof *v);
    if (!v) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    snprintf(v->dir, sizeof v->dir, "%s", dir);
    snprintf(v->name, sizeof v->name, "%s", name);
    snprintf(v->env_name, sizeof v->env_name, "%s", env_name ? env_name : "");
    v->env_id = env_id;
    char sub[1200];
    snprintf(sub, sizeof sub, "%s/%s", dir, name);
    if (io_mkdirs(sub, err, errlen)) {
        free(v);
        return NULL;
    }
    return v;
}

int io_vtk_write(io_vtk *v, const dem_world *w, char *err, size_t errlen) {
    if (v->n_steps > 0 && v->step[v->n_steps - 1] == w->step) return 0; /* this step is written */
    if (v->n_steps >= v->cap_steps) {
        int c = v->cap_steps ? 2 * v->cap_steps : 64;
        long *s = realloc(v->step, (size_t)c * sizeof *s);
        if (s) v->step = s;
        double *t = realloc(v->time, (size_t)c * sizeof *t);
        if (t) v->time = t;
        if (!s || !t)
            return snprintf(err, errlen, "out of memory for the VTK series %s", v->name), -1;
        v->cap_steps = c;
    }
    const vtk_stamp st = {w->time, (int64_t)w->step};
    char path[1400];
    snprintf(path, sizeof path, "%s/%s/%s_%09ld.vtp", v->dir, v->name, part_name[0], w->step);
    if (write_particles(v, w, &st, path, err, errlen)) return -1;
    snprintf(path, sizeof path, "%s/%s/%s_%09ld.vtp", v->dir, v->name, part_name[1], w->step);
    if (write_contacts(w, &st, path, err, errlen)) return -1;
    snprintf(path, sizeof path, "%s/%s/%s_%09ld.vtp", v->dir, v->name, part_name[2], w->step);
    if (write_walls(w, &st, path, err, errlen)) return -1;
    v->step[v->n_steps] = w->step;
    v->time[v->n_steps] = w->time;
    v->n_steps++;
    return write_collection(v, err, errlen);
}

int io_vtk_steps(const io_vtk *v) { return v->n_steps; }

size_t io_vtk_state_size(const io_vtk *v) {
    return 16 + (size_t)v->n_steps * 16 + (size_t)v->n_prev * 8;
}

void io_vtk_state_get(const io_vtk *v, void *out) {
    unsigned char *p = out;
    const int64_t h[2] = {v->n_steps, v->n_prev};
    memcpy(p, h, 16);
    p += 16;
    for (int s = 0; s < v->n_steps; s++) {
        const int64_t st = v->step[s];
        memcpy(p, &st, 8);
        memcpy(p + 8, &v->time[s], 8);
        p += 16;
    }
    if (v->n_prev) memcpy(p, v->theta_prev, (size_t)v->n_prev * 8);
}

int io_vtk_state_set(io_vtk *v, const void *in, size_t len) {
    const unsigned char *p = in;
    int64_t h[2];
    if (len < 16) return -1;
    memcpy(h, p, 16);
    if (h[0] < 0 || h[1] < 0 || h[0] > INT32_MAX || h[1] > INT32_MAX ||
        (uint64_t)len != 16 + (uint64_t)h[0] * 16 + (uint64_t)h[1] * 8)
        return -1;
    const int ns = (int)h[0], np = (int)h[1];
    long *st = malloc(((size_t)ns + 1) * sizeof *st);
    double *t = malloc(((size_t)ns + 1) * sizeof *t), *th = malloc(((size_t)np + 1) * sizeof *th);
    if (!st || !t || !th) {
        free(st);
        free(t);
        free(th);
        return -1;
    }
    p += 16;
    for (int s = 0; s < ns; s++, p += 16) {
        int64_t x;
        memcpy(&x, p, 8);
        st[s] = (long)x;
        memcpy(&t[s], p + 8, 8);
    }
    if (np) memcpy(th, p, (size_t)np * 8);
    free(v->step);
    free(v->time);
    free(v->theta_prev);
    v->step = st;
    v->time = t;
    v->theta_prev = th;
    v->n_steps = v->cap_steps = ns;
    v->n_prev = np;
    return 0;
}

void io_vtk_close(io_vtk *v) {
    if (!v) return;
    free(v->step);
    free(v->time);
    free(v->theta_prev);
    free(v);
}
