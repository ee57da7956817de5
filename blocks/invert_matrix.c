/* invert_matrix.c: Vensim's INVERT MATRIX(matrix[..., row, col], n): the inverse of the n by n
 * matrix made by the last two subscripts, for every element of the others
 * (tests/invert_matrix). Gauss-Jordan elimination with partial pivoting; a singular matrix
 * gives NaN. Each element is a helper evaluator given every element of its matrix (vector.c's
 * way), so n is at most 15.
 */
#include "vectors.h"

#include <math.h>

enum { IM_MAX = 15 };

/* args: row, column (1-based), n, then the n * n elements row by row */
static double invert_matrix_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    int r = (int)args[0] - 1, c = (int)args[1] - 1, n = (int)args[2];
    if (n < 1 || n > IM_MAX || nargs != 3 + n * n || r < 0 || r >= n || c < 0 || c >= n)
        return NAN;
    double a[IM_MAX][2 * IM_MAX];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            a[i][j] = args[3 + i * n + j];
            a[i][n + j] = i == j;
        }
    for (int col = 0; col < n; col++) {
        int piv = col;
        for (int i = col + 1; i < n; i++)
            if (fabs(a[i][col]) > fabs(a[piv][col]))
                piv = i;
        if (!(fabs(a[piv][col]) > 0))
            return NAN;
        for (int j = 0; j < 2 * n; j++) {
            double t = a[col][j];
            a[col][j] = a[piv][j];
            a[piv][j] = t;
        }
        double d = a[col][col];
        for (int j = 0; j < 2 * n; j++)
            a[col][j] /= d;
        for (int i = 0; i < n; i++) {
            if (i == col || a[i][col] == 0)
                continue;
            double f = a[i][col];
            for (int j = 0; j < 2 * n; j++)
                a[i][j] -= f * a[col][j];
        }
    }
    return a[r][n + c];
}

static const bk_block im_element = {
    .name = "invert matrix (element)",
    .min_args = 4,
    .max_args = 3 + IM_MAX * IM_MAX,
    .eval = invert_matrix_eval,
    .synopsis = "an element of an inverse matrix",
};

static ps_node *invert_matrix_lower(bk_lower *L, ps_node *call)
{
    const ps_node *m = call->args[0];
    const ps_node *rs = m->kind == PS_NAME && m->nargs >= 2 ? m->args[m->nargs - 2] : NULL;
    const ps_node *cs = rs ? m->args[m->nargs - 1] : NULL;
    int nr = bk_dim_size(L, rs), nc = bk_dim_size(L, cs);
    if (nr < 0 || nc < 0) {
        bk_error(L, m, "INVERT MATRIX needs a matrix whose last two subscripts name its "
                       "dimensions");
        return NULL;
    }
    double given;
    if (nr != nc || nr > IM_MAX ||
        (bk_initial_number(L, call->args[1], &given) && given != nr)) {
        bk_error(L, m, "INVERT MATRIX needs a square matrix of at most %d rows, as many as its "
                       "second argument says",
                 IM_MAX);
        return NULL;
    }
    int n = nr;
    ps_node *args[3 + IM_MAX * IM_MAX];
    int k = 0;
    args[k++] = bk_position(L, rs);
    args[k++] = bk_position(L, cs);
    args[k++] = bk_num(L, n);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            ps_node *e = bk_vec_subst(L, m, rs->name, bk_num(L, i + 1));
            args[k++] = e ? bk_vec_subst(L, e, cs->name, bk_num(L, j + 1)) : NULL;
        }
    for (int i = 0; i < k; i++)
        if (!args[i]) {
            bk_error(L, call, "out of memory lowering INVERT MATRIX");
            return NULL;
        }
    return bk_call(L, &im_element, args, k);
}

const bk_block bk_invert_matrix = {
    .name = "invert_matrix",
    .min_args = 2,
    .max_args = 2,
    .lower = invert_matrix_lower,
    .synopsis = "INVERT MATRIX(matrix[..., row, col], n): the inverse of an n by n matrix",
};
