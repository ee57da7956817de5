/* suggest.c: "did you mean": of the names a program knows, the one nearest to a name it did not
 * find, when it is near enough to be a slip of the fingers. Names are compared in their
 * canonical form (sd_canonical_name: case, spaces and underscores do not count) by the optimal
 * string alignment distance: Levenshtein's with the swap of two neighbouring letters as one
 * edit, since 'wieght' for 'weight' is one slip, not two. Knows nothing of models: model.c asks
 * it about variables and elements, the command line about options, subcommands and columns.
 */
#include "simple.h"

#include <string.h>

enum { SG_MAX = 128 }; /* longer names are compared on their first SG_MAX letters */

/* The optimal string alignment distance of a[0..la) and b[0..lb). */
static int sg_distance(const char *a, int la, const char *b, int lb)
{
    int rows[3][SG_MAX + 1]; /* the rows i - 2, i - 1 and i of the table, in turn */
    for (int j = 0; j <= lb; j++)
        rows[0][j] = j;
    for (int i = 1; i <= la; i++) {
        int *cur = rows[i % 3], *up = rows[(i + 2) % 3], *up2 = rows[(i + 1) % 3];
        cur[0] = i;
        for (int j = 1; j <= lb; j++) {
            int best = up[j - 1] + (a[i - 1] != b[j - 1]);
            if (up[j] + 1 < best)
                best = up[j] + 1;
            if (cur[j - 1] + 1 < best)
                best = cur[j - 1] + 1;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                up2[j - 2] + 1 < best)
                best = up2[j - 2] + 1;
            cur[j] = best;
        }
    }
    return rows[la % 3][lb];
}

int sd_name_distance(const char *a, const char *b)
{
    char ca[512], cb[512];
    sd_canonical_name(a, ca, sizeof ca);
    sd_canonical_name(b, cb, sizeof cb);
    int la = (int)strnlen(ca, SG_MAX), lb = (int)strnlen(cb, SG_MAX);
    return sg_distance(ca, la, cb, lb);
}

/* The slips a name of n letters may hold and still be recognised: one in a short name, where
 * two would make most names near each other, up to three in a long one. */
static int sg_allowed(size_t n) { return n <= 4 ? 1 : n <= 8 ? 2 : 3; }

const char *sd_suggest(const char *name, const char *const *candidates, int n)
{
    char want[512];
    sd_canonical_name(name, want, sizeof want);
    int best = sg_allowed(strlen(want)) + 1, at = -1;
    for (int i = 0; i < n; i++) {
        if (!candidates[i])
            continue;
        int dd = sd_name_distance(name, candidates[i]);
        /* a name all of whose letters changed ('z' for 'y') is another name, not a slip */
        if (dd > 0 && dd < best && (size_t)dd < strlen(want)) {
            best = dd;
            at = i;
        }
    }
    return at >= 0 ? candidates[at] : NULL;
}
