/* text_fontconfig.c - the font file of a family name, as fontconfig resolves it (text_font.h).
 * The labels are drawn in "DejaVu Sans"; fontconfig knows where a system keeps it (and, if it is
 * missing, the closest sans-serif it has), so no file path is fixed in the program. */
#include "text_font.h"

#include <fontconfig/fontconfig.h>
#include <stdio.h>
#include <string.h>

int text_font_find(const char *family, char *buf, size_t n) {
    FcConfig *cfg = FcInitLoadConfigAndFonts();
    if (!cfg) return -1;
    int rc = -1;
    FcPattern *pat = FcNameParse((const FcChar8 *)family);
    if (pat) {
        FcConfigSubstitute(cfg, pat, FcMatchPattern);
        FcDefaultSubstitute(pat);
        FcResult res;
        FcPattern *m = FcFontMatch(cfg, pat, &res);
        FcChar8 *file = NULL;
        if (m && FcPatternGetString(m, FC_FILE, 0, &file) == FcResultMatch && file &&
            strlen((const char *)file) < n) {
            snprintf(buf, n, "%s", (const char *)file);
            rc = 0;
        }
        if (m) FcPatternDestroy(m);
        FcPatternDestroy(pat);
    }
    FcConfigDestroy(cfg);
    return rc;
}
