/* scene_suggest.c - the edit distance for "did you mean" (scene_suggest.h). */
#include "scene_suggest.h"

#include <string.h>

int scene_edit_distance(const char *a, const char *b) {
    int la = (int)strlen(a), lb = (int)strlen(b);
    if (la > 40 || lb > 40) return 99;
    int d[41][41];
    for (int i = 0; i <= la; i++) d[i][0] = i;
    for (int j = 0; j <= lb; j++) d[0][j] = j;
    for (int i = 1; i <= la; i++)
        for (int j = 1; j <= lb; j++) {
            int c = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            int u = d[i - 1][j] + 1, l = d[i][j - 1] + 1;
            d[i][j] = c < u ? (c < l ? c : l) : (u < l ? u : l);
        }
    return d[la][lb];
}
