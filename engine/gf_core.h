/* gf_core.h: the interpolation of a graphical function, written once for two compilers.
 *
 * GF_CORE defines gf_core_eval(x, y, n, type, v) over plain arrays (type: 0 continuous,
 * 1 extrapolate, 2 discrete, 3 forward, 4 raw, as xm_gf_type). gf.c expands it; the native
 * code generator pastes its text (GF_CORE_TEXT) into every generated file that looks tables
 * up, so that generated code interpolates exactly as the interpreter does. Being a macro, it holds no
 * preprocessor lines and no comments survive into the text; the reasoning is here:
 * - the segment x[i] <= v < x[i+1] is first guessed from the x range (exact for evenly
 *   spaced points, the common case), then found by bisection (invariant x[lo] <= v < x[hi]);
 *   with repeated x values (a vertical jump) the last is taken, so the jump happens at that x;
 * - a line is measured from the point `at` (i or i+1) so that v = x[at] gives y[at] exactly,
 *   and a flat segment gives y[at] even for an infinite v, where dy * inf would be NaN;
 * - an extrapolated end segment needs two distinct x values to have a slope;
 * - raw data has a value at its points only: elsewhere it is Vensim's :NA:, -1.298074214633707e33
 *   (LX_VENSIM_NA in lexer.h).
 */
#ifndef SIMPLE_GF_CORE_H
#define SIMPLE_GF_CORE_H

#define GF_CORE                                                                                \
    static int gf_core_segment(const double *x, int n, double v)                               \
    {                                                                                          \
        double guess = (v - x[0]) / (x[n - 1] - x[0]) * (n - 1);                               \
        int i = (int)guess, lo = 0, hi = n - 1;                                                \
        if (i > n - 2)                                                                         \
            i = n - 2;                                                                         \
        if (i < 0)                                                                             \
            i = 0;                                                                             \
        if (x[i] <= v && v < x[i + 1])                                                         \
            return i;                                                                          \
        while (hi - lo > 1) {                                                                  \
            int mid = lo + (hi - lo) / 2;                                                      \
            if (x[mid] <= v)                                                                   \
                lo = mid;                                                                      \
            else                                                                               \
                hi = mid;                                                                      \
        }                                                                                      \
        return lo;                                                                             \
    }                                                                                          \
    static double gf_core_line(const double *x, const double *y, int i, int at, double v)      \
    {                                                                                          \
        double dy = y[i + 1] - y[i];                                                           \
        if (dy == 0)                                                                           \
            return y[at];                                                                      \
        return y[at] + dy * ((v - x[at]) / (x[i + 1] - x[i]));                                 \
    }                                                                                          \
    static double gf_core_raw(const double *x, const double *y, int n, double v)               \
    {                                                                                          \
        if (v < x[0] || v > x[n - 1])                                                          \
            return -1.298074214633707e33;                                                      \
        int i = n > 1 ? gf_core_segment(x, n, v) : 0;                                          \
        if (x[i] == v)                                                                         \
            return y[i];                                                                       \
        if (i + 1 < n && x[i + 1] == v)                                                        \
            return y[i + 1];                                                                   \
        return -1.298074214633707e33;                                                          \
    }                                                                                          \
    static double gf_core_eval(const double *x, const double *y, int n, int type, double v)    \
    {                                                                                          \
        if (v != v || n <= 0)                                                                  \
            return NAN;                                                                        \
        if (type == 4)                                                                         \
            return gf_core_raw(x, y, n, v);                                                    \
        if (n == 1)                                                                            \
            return y[0];                                                                       \
        if (v < x[0]) {                                                                        \
            if (type == 1 && x[1] > x[0])                                                      \
                return gf_core_line(x, y, 0, 0, v);                                            \
            return y[0];                                                                       \
        }                                                                                      \
        if (v >= x[n - 1]) {                                                                   \
            if (type == 1 && x[n - 1] > x[n - 2])                                              \
                return gf_core_line(x, y, n - 2, n - 1, v);                                    \
            return y[n - 1];                                                                   \
        }                                                                                      \
        int i = gf_core_segment(x, n, v);                                                      \
        if (type == 2)                                                                         \
            return y[i];                                                                       \
        if (type == 3)                                                                         \
            return v > x[i] ? y[i + 1] : y[i];                                                 \
        return gf_core_line(x, y, i, i, v);                                                    \
    }

#define GF_CORE_STR_(...) #__VA_ARGS__
#define GF_CORE_STR(...) GF_CORE_STR_(__VA_ARGS__)
#define GF_CORE_TEXT GF_CORE_STR(GF_CORE)

#endif
