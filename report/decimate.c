/* decimate.c: fewer samples for a plot or a chart without losing a peak. A plot cannot
 * show more than one value per pixel column, so the rows are cut into one run per pixel
 * (bucket) and each run keeps its smallest and largest value, with its first and last sample
 * so that the curve joins its neighbours where it really does. The kept samples are real
 * rows, in order: nothing is averaged or invented. */
#include <math.h>

#include "internal.h"

/* Adds index i to the sorted run out[0..*n) unless it is there. */
static void dc_insert(long *out, int *n, long i)
{
    int k = *n;
    while (k > 0 && out[k - 1] > i)
        k--;
    if (k > 0 && out[k - 1] == i)
        return;
    for (int j = *n; j > k; j--)
        out[j] = out[j - 1];
    out[k] = i;
    (*n)++;
}

long sd_decimate_rows(const double *const *ys, int nseries, long n, long nbuckets, long *keep)
{
    if (nbuckets < 1)
        nbuckets = 1;
    if (n <= (2 + 2 * (long)nseries) * nbuckets) {
        for (long i = 0; keep && i < n; i++)
            keep[i] = i;
        return n;
    }
    long count = 0;
    long run[2 + 2 * PR_MAX_LINES];
    for (long b = 0; b < nbuckets; b++) {
        /* bucket b: rows [b n / nbuckets, (b + 1) n / nbuckets), never empty as n > nbuckets */
        long lo = (long)((double)b * (double)n / (double)nbuckets);
        long hi = (long)((double)(b + 1) * (double)n / (double)nbuckets);
        if (hi > n)
            hi = n;
        int k = 0;
        dc_insert(run, &k, lo);
        dc_insert(run, &k, hi - 1);
        for (int s = 0; s < nseries && s < PR_MAX_LINES; s++) {
            const double *y = ys[s];
            long imin = -1, imax = -1;
            for (long i = lo; i < hi; i++) {
                if (isnan(y[i]))
                    continue;
                if (imin < 0 || y[i] < y[imin])
                    imin = i;
                if (imax < 0 || y[i] > y[imax])
                    imax = i;
            }
            if (imin >= 0) {
                dc_insert(run, &k, imin);
                dc_insert(run, &k, imax);
            }
        }
        for (int j = 0; j < k; j++)
            keep[count++] = run[j];
    }
    return count;
}

long sd_decimate(const double *y, long n, long nbuckets, long *keep)
{
    return sd_decimate_rows(&y, 1, n, nbuckets, keep);
}
