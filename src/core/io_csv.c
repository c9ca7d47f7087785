/* io_csv.c - reading CSV lines back (io_csv.h). */
#include "io_csv.h"

int io_csv_split(char **p, char **cells, int max) {
    int k = 0;
    char *s = *p;
    for (;;) {
        char *start = s, *w = s;
        if (*s == '"') {
            s++;
            start = w = s;
            while (*s && !(*s == '"' && s[1] != '"')) {
                if (*s == '"') s++;
                *w++ = *s++;
            }
            if (*s == '"') s++;
        } else {
            while (*s && *s != ',' && *s != '\n') w = ++s;
        }
        const char end = *s;
        *w = 0;
        if (k < max) cells[k++] = start;
        if (end == ',') {
            s++;
            continue;
        }
        if (end == '\n') s++;
        break;
    }
    *p = s;
    return k;
}
