/* validate_card.c - a gallery card's own check, as the run wrote it into checks.json (its
 * value, expect, tolerance and formula), for the studies that run a card at several seeds and
 * report the card's checks at each. */
#include <cJSON.h>
#include <math.h>
#include <string.h>

#include "validate.h"

static double number(const cJSON *o, const char *key) {
    const cJSON *v = cJSON_GetObjectItem(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

int val_card_check(const val_result *r, const char *name, val_card *out) {
    out->value = out->expect = out->tolerance = NAN;
    out->formula = "";
    out->pass = 0;
    const cJSON *c;
    cJSON_ArrayForEach(c, r->checks) {
        const cJSON *n = cJSON_GetObjectItem(c, "name"), *f = cJSON_GetObjectItem(c, "formula");
        if (!cJSON_IsString(n) || strcmp(n->valuestring, name)) continue;
        out->value = number(c, "value");
        out->expect = number(c, "expect");
        out->tolerance = number(c, "tolerance");
        out->formula = cJSON_IsString(f) ? f->valuestring : "";
        out->pass = cJSON_IsTrue(cJSON_GetObjectItem(c, "pass"));
        return 0;
    }
    return -1;
}
