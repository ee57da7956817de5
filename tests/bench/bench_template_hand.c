/* bench_template_hand.c: the SIMPLE template's equations written by hand in plain C, timed, so
 * that the template's run time can be put beside it (issue 4, "Speed"). The equations are those
 * of the independent reference tests/sixdof_ref.c (../shared/spec/sixdof.md without the DSF
 * deck deformation), compiled into this executable: the state derivative is one loop over the
 * active mounts with everything precomputed, the integrator a plain RK2 loop over a fixed state
 * vector, nothing allocated during the run. Every step also computes what the template writes:
 * cg and angular acceleration, the 8 corner points' acceleration, velocity and relative
 * displacement (integrated states), mount deflection and force, the peaks, the bottoming and
 * topping counts and the excursion envelope.
 *
 * The case is "default-like" (simple-template.md, Defaults shipped; our own numbers, not the
 * template's): a 350 lb cabinet 24 (X) x 34 (Y) x 60 (Z) in, G 28 in above the base, inertia of
 * a uniform box about G; four base mounts under the bottom corners (elastic centre 2 in below
 * the base), two sway mounts on the back (+Y) face near the top with their CT axis along Y;
 * wire-rope-like curves (CT softening in compression, stiffening in tension; roll and shear
 * nearly linear), 12 % (CT) and 10 % (roll, shear) of critical damping by Eq. 7, strokes 2.0 in
 * compression and 1.5 in tension. Input, sampled every 1e-4 s like a graphical function of time:
 * a deck-simulator-like vertical velocity, the step response of a 14 Hz deck with 5 % damping,
 *   vz(t) = V (1 - exp(-z w t) (cos(wd t) + z w / wd sin(wd t))),  V = 60 in/s, w = 2 pi 14,
 * (a step that overshoots to 1.85 V and rings down at 14 Hz) and an athwartship step
 * vy = 0.25 V (1 - cos(pi t / 1 ms)) / 2, then 0.25 V. 2 s at dt = 1e-4, RK2 (explicit midpoint).
 * The 22-mount case adds 8 more base mounts (type 4) along the bottom edges, 4 more back sway
 * mounts (type 2) and 4 side sway mounts (type 3) on the +-X faces with their CT axis along X.
 *
 * With RK2 the same physics is also run tuned (bt_, below: principal-axis states, dot
 * products, search-free curves, loops that vectorise, the points' displacements out of the
 * stages), the denominator of issue 16's ratio; it must agree with the plain version to 1e-9
 * relative on the final state, the peaks, the envelope and the CT extremes, and exactly on the
 * bottoming and topping counts, or the benchmark fails.
 *
 * Usage: bench_template_hand [-r repeats] [-m euler|rk2|rk4] [-t stop] [-d dt]
 * Prints, per case, the best and median run time of the repeats, steps/s and derivative
 * evaluations/s, a few results (peak cg acceleration, envelope, bottoming counts), then the
 * tuned version's times and its agreement with the plain one.
 */
#include "../sixdof_ref.c"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define BH_V 60.0     /* vertical velocity step, in/s */
#define BH_F 14.0     /* deck frequency, Hz */
#define BH_ZETA 0.05  /* deck damping */
#define BH_ATH 0.25   /* athwartship / vertical */
#define BH_RISE 1e-3  /* athwartship rise time, s */
#define BH_SAMPLE 1e-4

static double bh_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* wire-rope-like curves, scaled from a small-deflection stiffness k (lbf/in) */
static void bh_ct_curve(sx_curve *c, double k)
{
    const double d[] = {-2.5, -2, -1.5, -1, -0.5, 0, 0.25, 0.5, 1, 1.5, 2, 2.5, 3};
    const double f[] = {-4.4, -3.0, -1.95, -1.15, -0.53, 0, 0.24, 0.46, 0.80, 1.05, 1.22, 1.4, 2.6};
    double ff[13];
    for (int i = 0; i < 13; i++)
        ff[i] = k * f[i];
    sx_curve_set(c, 13, d, ff);
}

static void bh_lin_curve(sx_curve *c, double k)
{
    const double d[] = {-3, -2, -1, 0, 1, 2, 3};
    const double f[] = {-2.85, -1.93, -0.98, 0, 0.98, 1.93, 2.85};
    double ff[7];
    for (int i = 0; i < 7; i++)
        ff[i] = k * f[i];
    sx_curve_set(c, 7, d, ff);
}

static void bh_mount(sx_params *p, int i, int type, double x, double y, double z, double ax,
                     double ay, double az)
{
    p->mount_active[i] = 1;
    p->mount_type[i] = type;
    p->mount_position[i][0] = x;
    p->mount_position[i][1] = y;
    p->mount_position[i][2] = z;
    p->mount_angle[i][0] = ax;
    p->mount_angle[i][1] = ay;
    p->mount_angle[i][2] = az;
}

static void bh_case(sx_params *p, int all22, sx_series vs[3], const double *ts, const double *vy,
                    const double *vz, int ns)
{
    sx_defaults(p);
    const double W = 350, lx = 24, ly = 34, lz = 60, zg = 28, m = W / SX_G;
    p->weight = W;
    p->Ix = m / 12 * (ly * ly + lz * lz);
    p->Iy = m / 12 * (lx * lx + lz * lz);
    p->Iz = m / 12 * (lx * lx + ly * ly);
    p->cg_ref[2] = zg + 3; /* G 31 in above R's origin (the deck, 1 in below the mounts' centres) */
    const double zb = -zg - 2;       /* base mounts' elastic centre */
    const double zt = lz - zg - 4;   /* sway mounts near the top */
    /* types: 0 base, 1 sway (back), 2 side sway, 3 small base */
    bh_mount(p, 0, 0, 12, 17, zb, 0, 0, 0);
    bh_mount(p, 1, 0, -12, 17, zb, 0, 0, 0);
    bh_mount(p, 2, 0, -12, -17, zb, 0, 0, 0);
    bh_mount(p, 3, 0, 12, -17, zb, 0, 0, 0);
    /* back (+Y) sway mounts: tx = 90 makes CT = -d_y, compression when the body moves to +Y */
    bh_mount(p, 4, 1, 8, 19, zt, 90, 0, 0);
    bh_mount(p, 5, 1, -8, 19, zt, 90, 0, 0);
    if (all22) {
        int i = 6;
        const double bx[8] = {0, 0, 12, -12, 6, -6, 6, -6}, by[8] = {17, -17, 0, 0, 17, 17, -17, -17};
        for (int j = 0; j < 8; j++)
            bh_mount(p, i++, 3, bx[j], by[j], zb, 0, 0, 0);
        bh_mount(p, i++, 1, 0, 19, zt, 90, 0, 0);
        bh_mount(p, i++, 1, 10, 19, 12, 90, 0, 0);
        bh_mount(p, i++, 1, -10, 19, 12, 90, 0, 0);
        bh_mount(p, i++, 1, 0, 19, 12, 90, 0, 0);
        /* +X face: ty = -90 makes CT = -d_x; -X face: ty = +90, CT = +d_x */
        bh_mount(p, i++, 2, 14, 0, zt, 0, -90, 0);
        bh_mount(p, i++, 2, -14, 0, zt, 0, 90, 0);
        bh_mount(p, i++, 2, 14, 0, 12, 0, -90, 0);
        bh_mount(p, i++, 2, -14, 0, 12, 0, 90, 0);
    }
    const double kct[4] = {600, 250, 200, 150}, ksh[4] = {420, 180, 150, 110};
    for (int t = 0; t < 4; t++) {
        bh_lin_curve(&p->ld[t][SX_ROLL], ksh[t]);
        bh_lin_curve(&p->ld[t][SX_SHEAR], 0.9 * ksh[t]);
        bh_ct_curve(&p->ld[t][SX_CT], kct[t]);
        for (int k = 0; k < 3; k++) {
            p->zeta[t][k] = k == SX_CT ? 0.12 : 0.10;
            p->dN[t][k] = k == SX_CT ? 0.5 : 0.3;
        }
        p->stroke_compression[t] = 2.0;
        p->stroke_tension[t] = 1.5;
    }
    vs[0].n = 0;
    vs[1] = (sx_series){ns, ts, vy};
    vs[2] = (sx_series){ns, ts, vz};
    for (int k = 0; k < 3; k++)
        p->v_series[k] = vs[k];
    sx_box_corners(p, lx, ly, -zg, lz - zg); /* the cabinet's corners */
}

/* ---- the same physics, tuned (issue 16, part 3) ----
 * What makes it fast, each step the plain version's arithmetic up to rounding:
 *   - the mount states are the principal-axis deflections dm = R d, so an axis's rate is one
 *     dot product, rate_ik = H_ik . (A V, A w) - G_ik . (u, Omega), with the run's constant
 *     6-vectors G_ik = (R_k, e_i x R_k) and H_ik = (R_k, s_i x R_k), and the generalised force
 *     is the one sum of Fm_ik G_ik;
 *   - the curves are looked up without a search: a bucket grid over the knots, no wider than
 *     the narrowest segment, gives the segment (at most one step on), with its slope stored;
 *   - the axes are laid out as arrays (structure of arrays), so the loops over them vectorise;
 *   - the output points' relative displacements, which no derivative needs, are not states:
 *     they are linear in the integrals of u, Omega, A V and A w (12 states for any number of
 *     points), which RK2 integrates as it would the 24 point states, and are formed once a
 *     step from them, beside the peaks, the envelope and the bottoming counts;
 *   - input components that are absent for the whole run are not looked up. */
enum { BT_AXES = 3 * SX_MAX_MOUNTS, BT_BUCKETS = 256, BT_DM = 18 };

typedef struct {
    int n, nb;                  /* knots; buckets */
    double d0, inv_h;           /* the grid: bucket of x = (int)((x - d0) * inv_h) */
    double d[SX_MAX_CURVE];     /* knots */
    double f[SX_MAX_CURVE];     /* forces at the knots */
    double slope[SX_MAX_CURVE]; /* of each segment (the first and last extrapolate) */
    unsigned char seg[BT_BUCKETS]; /* the segment at each bucket's left edge */
} bt_curve;

typedef struct {
    int na;                         /* axes: 3 per active mount */
    double G[6][BT_AXES];           /* body motion -> axis rate; axis force -> (F, M) */
    double H[6][BT_AXES];           /* base motion (A V, A w) -> axis rate */
    double sc[BT_AXES], c[BT_AXES]; /* scale factor, damping coefficient */
    const bt_curve *cv[BT_AXES];    /* the axis's curve */
    bt_curve curve[SX_NTYPES][3];
    double m_inv, grav[3], I[3][3], Iinv[3][3], A[3][3], g;
    int nv, vk[6];                  /* input components given: 0..2 V, 3..5 w */
    const sx_series *ser[6];
    double ser_inv_h[6], scale[6];
    int np;
    double q[SX_MAX_POINTS][3], sp[SX_MAX_POINTS][3], dp0[SX_MAX_POINTS][3];
    int nm, loc[SX_MAX_MOUNTS];
    double stroke_c[SX_MAX_MOUNTS], stroke_t[SX_MAX_MOUNTS];
    int n;                          /* state: u, Omega, the integrals of u, Omega, A V, A w
                                     * (BT_DM), then dm */
    double y0[BT_DM + BT_AXES];     /* the initial state */
    const sx_model *src;            /* what it was made from (the summary's start) */
} bt_model;

static void bt_curve_make(bt_curve *b, const sx_curve *c)
{
    int n = c->n;
    double minw = HUGE_VAL;
    b->n = n;
    for (int j = 0; j < n; j++) {
        b->d[j] = c->d[j];
        b->f[j] = c->f[j];
        if (j + 1 < n) {
            b->slope[j] = (c->f[j + 1] - c->f[j]) / (c->d[j + 1] - c->d[j]);
            minw = fmin(minw, c->d[j + 1] - c->d[j]);
        }
    }
    double span = c->d[n - 1] - c->d[0];
    int nb = (int)ceil(span / minw);
    b->nb = nb < 1 ? 1 : nb > BT_BUCKETS ? BT_BUCKETS : nb;
    b->d0 = c->d[0];
    b->inv_h = b->nb / span;
    for (int k = 0, j = 0; k < b->nb; k++) {
        double x = c->d[0] + k / b->inv_h;
        while (j < n - 2 && c->d[j + 1] <= x)
            j++;
        b->seg[k] = (unsigned char)j;
    }
}

/* The force at x on the segment sx_seg picks (below the second knot the first segment, from
 * the next-to-last knot on the last): the bucket's segment, stepped on while x is past its
 * right end, which happens at most a few times when buckets are capped. */
static inline double bt_ld(const bt_curve *b, double x)
{
    double u = (x - b->d0) * b->inv_h;
    int j;
    if (!(u > 0))
        j = 0;
    else if (u >= b->nb)
        j = b->n - 2;
    else {
        j = b->seg[(int)u];
        while (j < b->n - 2 && x >= b->d[j + 1])
            j++;
        if (j > 0 && x < b->d[j]) /* rounding in u: one back */
            j--;
    }
    return b->f[j] + b->slope[j] * (x - b->d[j]);
}

static void bt_prepare(bt_model *t, const sx_model *m)
{
    memset(t, 0, sizeof *t);
    t->src = m;
    const sx_params *P = &m->p;
    for (int ty = 0; ty < SX_NTYPES; ty++)
        for (int k = 0; k < 3; k++)
            if (P->ld[ty][k].n >= 2)
                bt_curve_make(&t->curve[ty][k], &P->ld[ty][k]);
    t->nm = m->nm;
    t->na = 3 * m->nm;
    for (int j = 0; j < m->nm; j++) {
        const sx_mount *mt = &m->mt[j];
        t->loc[j] = mt->loc;
        t->stroke_c[j] = mt->stroke_c;
        t->stroke_t[j] = mt->stroke_t;
        for (int k = 0; k < 3; k++) {
            int a = 3 * j + k;
            const double *R = mt->R[k];
            double eR[3], sR[3], dm = 0;
            sx_cross(mt->e, R, eR);
            sx_cross(mt->s, R, sR);
            for (int c = 0; c < 3; c++) {
                t->G[c][a] = R[c];
                t->G[3 + c][a] = eR[c];
                t->H[c][a] = R[c];
                t->H[3 + c][a] = sR[c];
                dm += R[c] * m->d0[j][c]; /* the static deflection, principal axes */
            }
            t->sc[a] = mt->sc[k];
            t->c[a] = mt->c[k];
            t->cv[a] = &t->curve[mt->type][k];
            t->y0[BT_DM + a] = dm;
        }
    }
    t->n = BT_DM + t->na;
    t->m_inv = 1 / m->m;
    t->g = P->g;
    memcpy(t->grav, m->grav, sizeof t->grav);
    memcpy(t->I, m->I, sizeof t->I);
    memcpy(t->Iinv, m->Iinv, sizeof t->Iinv);
    memcpy(t->A, m->A, sizeof t->A);
    for (int k = 0; k < 6; k++) {
        const sx_series *s = k < 3 ? &P->v_series[k] : &P->w_series[k - 3];
        double scale = k < 3 ? P->input_scale[k] : P->rotation_input_scale[k - 3];
        if (s->n == 0 || scale == 0)
            continue;
        t->vk[t->nv] = k;
        t->ser[t->nv] = s;
        t->ser_inv_h[t->nv] = m->ser_inv_h[k / 3][k % 3];
        t->scale[t->nv] = scale;
        t->nv++;
    }
    t->np = m->np;
    memcpy(t->q, m->q, sizeof t->q);
    memcpy(t->sp, m->sp, sizeof t->sp);
    memcpy(t->dp0, m->dp0, sizeof t->dp0);
}

/* (A V, A w) at time. */
static inline void bt_base(const bt_model *t, double time, double b[6])
{
    double in[6] = {0, 0, 0, 0, 0, 0};
    for (int i = 0; i < t->nv; i++) {
        const sx_series *s = t->ser[i];
        double v = t->ser_inv_h[i] > 0 ? sx_series_fast(s, time, t->ser_inv_h[i])
                                       : sx_series_at(s, time);
        in[t->vk[i]] = v * t->scale[i];
    }
    sx_mv(t->A, in, b);
    sx_mv(t->A, in + 3, b + 3);
}

static void bt_deriv(const bt_model *t, double time, const double *restrict y,
                     double *restrict dy)
{
    double b[6], Fm[BT_AXES], Fg[6];
    bt_base(t, time, b);
    const double *dm = y + BT_DM;
    double *ddm = dy + BT_DM;
    const int na = t->na;
    for (int a = 0; a < na; a++) /* the rates */
        ddm[a] = t->H[0][a] * b[0] + t->H[1][a] * b[1] + t->H[2][a] * b[2] +
                 t->H[3][a] * b[3] + t->H[4][a] * b[4] + t->H[5][a] * b[5] -
                 (t->G[0][a] * y[0] + t->G[1][a] * y[1] + t->G[2][a] * y[2] +
                  t->G[3][a] * y[3] + t->G[4][a] * y[4] + t->G[5][a] * y[5]);
    for (int a = 0; a < na; a++)
        Fm[a] = t->sc[a] * bt_ld(t->cv[a], dm[a]) + t->c[a] * ddm[a];
    /* the generalised force: six sums side by side, so that no add waits on the one before */
    double F0 = 0, F1 = 0, F2 = 0, F3 = 0, F4 = 0, F5 = 0;
    for (int a = 0; a < na; a++) {
        F0 += Fm[a] * t->G[0][a];
        F1 += Fm[a] * t->G[1][a];
        F2 += Fm[a] * t->G[2][a];
        F3 += Fm[a] * t->G[3][a];
        F4 += Fm[a] * t->G[4][a];
        F5 += Fm[a] * t->G[5][a];
    }
    Fg[0] = F0, Fg[1] = F1, Fg[2] = F2, Fg[3] = F3, Fg[4] = F4, Fg[5] = F5;
    for (int k = 0; k < 3; k++)
        dy[k] = (Fg[k] + t->grav[k]) * t->m_inv;
    double IOm[3], gyro[3], Mo[3];
    sx_mv(t->I, y + 3, IOm);
    sx_cross(y + 3, IOm, gyro);
    for (int k = 0; k < 3; k++)
        Mo[k] = Fg[3 + k] - gyro[k];
    sx_mv(t->Iinv, Mo, dy + 3);
    for (int k = 0; k < 6; k++) {
        dy[6 + k] = y[k];     /* the integrals of u and Omega */
        dy[12 + k] = b[k];    /* of A V and A w */
    }
}

/* The row at a step's start from its state and first stage, into the summary as
 * sx_summary_row takes it (the points' relative displacements formed from the integrals). */
static void bt_summary_row(const bt_model *t, sx_summary *s, double time, const double *y,
                           const double *k1, int *inb, int *intp)
{
    const double ig = 1 / t->g;
    for (int k = 0; k < 3; k++) {
        double a = fabs(k1[k] * ig);
        if (a > s->peak_cg_acc[k]) {
            s->peak_cg_acc[k] = a;
            s->t_peak_cg_acc[k] = time;
        }
        s->peak_ang_acc[k] = fmax(s->peak_ang_acc[k], fabs(k1[3 + k]));
    }
    const double *Om = y + 3, *X = y + 6, *Th = y + 9, *Dv = y + 12, *Dw = y + 15;
    for (int j = 0; j < t->np; j++) {
        double aq[3], oq[3], ooq[3], ws[3], tq[3];
        sx_cross(k1 + 3, t->q[j], aq);
        sx_cross(Om, t->q[j], oq);
        sx_cross(Om, oq, ooq);
        sx_cross(Dw, t->sp[j], ws);
        sx_cross(Th, t->q[j], tq);
        for (int k = 0; k < 3; k++) {
            double a = fabs((k1[k] + aq[k] + ooq[k]) * ig);
            double x = t->dp0[j][k] + Dv[k] + ws[k] - X[k] - tq[k];
            if (a > s->peak_point_acc[j][k])
                s->peak_point_acc[j][k] = a;
            if (x > s->point_max[j][k])
                s->point_max[j][k] = x;
            if (x < s->point_min[j][k])
                s->point_min[j][k] = x;
            if (x > s->env_max[k])
                s->env_max[k] = x;
            if (x < s->env_min[k])
                s->env_min[k] = x;
        }
    }
    for (int j = 0; j < t->nm; j++) {
        int loc = t->loc[j];
        double ct = y[BT_DM + 3 * j + SX_CT];
        if (ct > s->ct_max[loc])
            s->ct_max[loc] = ct;
        if (ct < s->ct_min[loc])
            s->ct_min[loc] = ct;
        int bo = ct > t->stroke_c[j], tp = ct < -t->stroke_t[j];
        s->bottoming[loc] += bo && !inb[j];
        s->topping[loc] += tp && !intp[j];
        inb[j] = bo;
        intp[j] = tp;
    }
}

/* RK2 (explicit midpoint) for round(t_end / dt) steps, the summary on every row; y receives
 * the final state. Nothing allocated. */
static long bt_run(const bt_model *t, double dt, double t_end, double *y, sx_summary *s)
{
    double k1[BT_DM + BT_AXES], k2[BT_DM + BT_AXES], ym[BT_DM + BT_AXES];
    int inb[SX_MAX_MOUNTS] = {0}, intp[SX_MAX_MOUNTS] = {0};
    const int n = t->n;
    memcpy(y, t->y0, sizeof(double) * (size_t)n);
    sx_summary_start(t->src, s);
    long nsteps = lround(t_end / dt);
    for (long step = 0;; step++) {
        double time = (double)step * dt;
        bt_deriv(t, time, y, k1);
        bt_summary_row(t, s, time, y, k1, inb, intp);
        if (step >= nsteps)
            break;
        for (int i = 0; i < n; i++)
            ym[i] = y[i] + dt / 2 * k1[i];
        bt_deriv(t, time + dt / 2, ym, k2);
        for (int i = 0; i < n; i++)
            y[i] += dt * k2[i];
    }
    s->steps = nsteps;
    return nsteps;
}

static int bh_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

int main(int argc, char **argv)
{
    int repeats = 10;
    sx_method method = SX_RK2;
    double stop = 2.0, dt = 1e-4;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-r") && i + 1 < argc)
            repeats = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-t") && i + 1 < argc)
            stop = atof(argv[++i]);
        else if (!strcmp(argv[i], "-d") && i + 1 < argc)
            dt = atof(argv[++i]);
        else if (!strcmp(argv[i], "-m") && i + 1 < argc) {
            const char *s = argv[++i];
            method = !strcmp(s, "euler") ? SX_EULER : !strcmp(s, "rk4") ? SX_RK4 : SX_RK2;
        } else {
            fprintf(stderr, "usage: %s [-r repeats] [-m euler|rk2|rk4] [-t stop] [-d dt]\n",
                    argv[0]);
            return 2;
        }
    }
    if (repeats < 1)
        repeats = 1;
    const char *mname = method == SX_EULER ? "euler" : method == SX_RK4 ? "rk4" : "rk2";
    int evals = method == SX_EULER ? 1 : method == SX_RK2 ? 2 : 4;

    /* the input, sampled */
    int ns = (int)lround(fmax(stop, 2.0) / BH_SAMPLE) + 1;
    double *ts = malloc(sizeof(double) * (size_t)ns), *vy = malloc(sizeof(double) * (size_t)ns),
           *vz = malloc(sizeof(double) * (size_t)ns);
    double *times = malloc(sizeof(double) * (size_t)repeats);
    if (!ts || !vy || !vz || !times)
        return 1;
    const double w = 2 * SX_PI * BH_F, wd = w * sqrt(1 - BH_ZETA * BH_ZETA);
    for (int i = 0; i < ns; i++) {
        double t = i * BH_SAMPLE;
        ts[i] = t;
        vz[i] = BH_V * (1 - exp(-BH_ZETA * w * t) * (cos(wd * t) + BH_ZETA * w / wd * sin(wd * t)));
        vy[i] = BH_ATH * BH_V * (t < BH_RISE ? (1 - cos(SX_PI * t / BH_RISE)) / 2 : 1);
    }

    printf("bench_template_hand: sixdof.md by hand in C (tests/sixdof_ref.c), %s, dt = %g, "
           "%g s, %d repeats\n",
           mname, dt, stop, repeats);
    printf("input: vz = 14 Hz deck step response, V = %g in/s, zeta %g; vy = %g V step\n", BH_V,
           BH_ZETA, BH_ATH);
    static sx_params p;
    static sx_model m;
    static sx_summary sum;
    sx_series vs[3];
    for (int all22 = 0; all22 < 2; all22++) {
        bh_case(&p, all22, vs, ts, vy, vz, ns);
        double tp0 = bh_now();
        if (sx_prepare(&m, &p) != 0) {
            fprintf(stderr, "bench_template_hand: the case does not prepare (equilibrium)\n");
            return 1;
        }
        double tprep = bh_now() - tp0;
        long steps = 0;
        for (int r = 0; r < repeats; r++) {
            double t0 = bh_now();
            steps = sx_run(&m, method, dt, stop, NULL, NULL, NULL, &sum);
            times[r] = bh_now() - t0;
        }
        qsort(times, (size_t)repeats, sizeof(double), bh_cmp);
        double best = times[0], med = times[repeats / 2];
        sx_modes md;
        sx_modal(&m, SX_K_TANGENT, &md);
        double fu[3];
        sx_uncoupled_frequency(&m, fu);

        printf("\n%d mounts (%d states): prepare + equilibrium %.3f ms (%d Newton iterations)\n",
               m.nm, m.nstate, 1e3 * tprep, m.eq_iterations);
        printf("  run time  best %.3f ms  median %.3f ms   %ld steps\n", 1e3 * best, 1e3 * med,
               steps);
        printf("  steps/s   %.4g (best)  %.4g (median)   derivative evaluations/s %.4g\n",
               (double)steps / best, (double)steps / med,
               (double)(steps * evals + 1) / best);
        printf("  static: z %.4f in, rx %.3g ry %.3g rad; base CT deflection %.4f in\n", m.xs[2],
               m.ths[0], m.ths[1], m.d0[0][2]);
        printf("  modes (tangent at rest) Hz: %.3f %.3f %.3f %.3f %.3f %.3f\n", md.freq[0],
               md.freq[1], md.freq[2], md.freq[3], md.freq[4], md.freq[5]);
        printf("  uncoupled Hz: x %.3f  y %.3f  z %.3f\n", fu[0], fu[1], fu[2]);
        printf("  peak cg acceleration g: x %.4f  y %.4f  z %.4f (z at %.4f s)\n",
               sum.peak_cg_acc[0], sum.peak_cg_acc[1], sum.peak_cg_acc[2], sum.t_peak_cg_acc[2]);
        double pk = 0;
        for (int j = 0; j < m.np; j++)
            for (int k = 0; k < 3; k++)
                pk = fmax(pk, sum.peak_point_acc[j][k]);
        printf("  peak point acceleration %.4f g\n", pk);
        printf("  envelope in: x %+.4f %+.4f  y %+.4f %+.4f  z %+.4f %+.4f\n", sum.env_min[0],
               sum.env_max[0], sum.env_min[1], sum.env_max[1], sum.env_min[2], sum.env_max[2]);
        int tb = 0, tt = 0;
        printf("  bottoming/topping per mount:");
        for (int j = 0; j < m.nm; j++) {
            int loc = m.mt[j].loc;
            tb += sum.bottoming[loc];
            tt += sum.topping[loc];
            printf(" m%d %d/%d", loc + 1, sum.bottoming[loc], sum.topping[loc]);
        }
        printf("\n  bottoming total %d, topping total %d; max CT %.4f in, min CT %.4f in (m1)\n",
               tb, tt, sum.ct_max[0], sum.ct_min[0]);
        if (method != SX_RK2) {
            printf("  tuned: written for RK2 only\n");
            continue;
        }
        /* the tuned version: timed the same way, and its results put beside the plain one's */
        static bt_model bt;
        static sx_summary tsum;
        double yt[BT_DM + BT_AXES], yp[SX_MAX_STATE];
        bt_prepare(&bt, &m);
        for (int r = 0; r < repeats; r++) {
            double t0 = bh_now();
            bt_run(&bt, dt, stop, yt, &tsum);
            times[r] = bh_now() - t0;
        }
        qsort(times, (size_t)repeats, sizeof(double), bh_cmp);
        double tbest = times[0], tmed = times[repeats / 2];
        sx_initial_state(&m, yp);
        sx_run(&m, method, dt, stop, yp, NULL, NULL, NULL);
        /* the largest difference, relative to the quantity's size (floor 1e-3: in/s, in, g) */
        double worst = 0;
#define BT_CMP(a, b) worst = fmax(worst, fabs((a) - (b)) / fmax(1e-3, fmax(fabs(a), fabs(b))))
        for (int k = 0; k < 6; k++)
            BT_CMP(yt[k], yp[k]);
        for (int j = 0; j < m.nm; j++)
            for (int k = 0; k < 3; k++) {
                double dm = 0;
                for (int c = 0; c < 3; c++)
                    dm += m.mt[j].R[k][c] * yp[6 + 3 * j + c];
                BT_CMP(yt[BT_DM + 3 * j + k], dm);
            }
        for (int k = 0; k < 3; k++) {
            BT_CMP(tsum.peak_cg_acc[k], sum.peak_cg_acc[k]);
            BT_CMP(tsum.env_max[k], sum.env_max[k]);
            BT_CMP(tsum.env_min[k], sum.env_min[k]);
            for (int j = 0; j < m.np; j++)
                BT_CMP(tsum.peak_point_acc[j][k], sum.peak_point_acc[j][k]);
        }
        int same_counts = 1;
        for (int j = 0; j < m.nm; j++) {
            int loc = m.mt[j].loc;
            BT_CMP(tsum.ct_max[loc], sum.ct_max[loc]);
            BT_CMP(tsum.ct_min[loc], sum.ct_min[loc]);
            same_counts &= tsum.bottoming[loc] == sum.bottoming[loc] &&
                           tsum.topping[loc] == sum.topping[loc];
        }
#undef BT_CMP
        printf("  tuned     best %.3f ms  median %.3f ms   %.0f ns per step\n", 1e3 * tbest,
               1e3 * tmed, 1e9 * tbest / (double)steps);
        printf("  tuned against plain: largest relative difference %.2g (final state, peaks, "
               "envelope, CT extremes), bottoming and topping counts %s\n", worst,
               same_counts ? "the same" : "DIFFERENT");
        if (!(worst <= 1e-9) || !same_counts) {
            fprintf(stderr, "bench_template_hand: the tuned version disagrees with the plain "
                            "one\n");
            return 1;
        }
    }
    free(ts);
    free(vy);
    free(vz);
    free(times);
    return 0;
}
