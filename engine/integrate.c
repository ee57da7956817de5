/* integrate.c: the integrators. Euler, RK2 (explicit midpoint, as Vensim), RK2-Heun and RK4
 * are our own loops over the contiguous stock vector: SUNDIALS 6.4's ARKODE gives wrong
 * answers at fixed step, so it is not used. RK45 is our own Dormand-Prince 5(4) with error
 * control; CVODE (BDF or Adams, dense Newton) is there for stiff models. The adaptive methods
 * land exactly on every save time.
 *
 * In every method the values at a step's start come from one evaluation at that time
 * (sim_official), which is also the row written; the Runge-Kutta stages evaluate again at their
 * own times while STEP, PULSE and RAMP keep reading the step's start time.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "diag.h"
#include "sim.h"

/* y = y0 + h * k over the stocks */
static void ig_axpy(double *y, const double *y0, double h, const double *k, int n)
{
    for (int i = 0; i < n; i++)
        y[i] = y0[i] + h * k[i];
}

/* Evaluates the derivatives at time t with the stocks set to y, into k. */
static void ig_stage(sd_sim *s, double t, double step_time, double *k)
{
    const sd_model *m = s->m;
    sim_eval(s, t, step_time);
    memcpy(k, s->v + m->deriv_base, (size_t)m->nstocks * sizeof(double));
}

int ig_run_fixed(sd_sim *s)
{
    const sd_model *m = s->m;
    const int n = m->nstocks;
    double *y = s->v + m->stock_base;
    const double *dydt = s->v + m->deriv_base;
    const double dt = s->dt;

    for (long step = 0;; step++) {
        double t = s->start + (double)step * dt;
        int last = step >= s->nsteps;
        int rc = sim_official(s, t, last || step % s->save_every == 0);
        if (rc != SD_OK || s->stopped || last)
            return rc;
        switch (s->method) {
        case SD_RK2: /* explicit midpoint */
            memcpy(s->y0, y, (size_t)n * sizeof(double));
            memcpy(s->k1, dydt, (size_t)n * sizeof(double));
            ig_axpy(y, s->y0, dt / 2, s->k1, n);
            ig_stage(s, t + dt / 2, t, s->k2);
            ig_axpy(y, s->y0, dt, s->k2, n);
            break;
        case SD_RK2_HEUN:
            memcpy(s->y0, y, (size_t)n * sizeof(double));
            memcpy(s->k1, dydt, (size_t)n * sizeof(double));
            ig_axpy(y, s->y0, dt, s->k1, n);
            ig_stage(s, t + dt, t, s->k2);
            for (int i = 0; i < n; i++)
                y[i] = s->y0[i] + dt / 2 * (s->k1[i] + s->k2[i]);
            break;
        case SD_RK4:
            memcpy(s->y0, y, (size_t)n * sizeof(double));
            memcpy(s->k1, dydt, (size_t)n * sizeof(double));
            ig_axpy(y, s->y0, dt / 2, s->k1, n);
            ig_stage(s, t + dt / 2, t, s->k2);
            ig_axpy(y, s->y0, dt / 2, s->k2, n);
            ig_stage(s, t + dt / 2, t, s->k3);
            ig_axpy(y, s->y0, dt, s->k3, n);
            ig_stage(s, t + dt, t, s->k4);
            for (int i = 0; i < n; i++)
                y[i] = s->y0[i] +
                       dt / 6 * (s->k1[i] + 2 * s->k2[i] + 2 * s->k3[i] + s->k4[i]);
            break;
        default: /* Euler */
            for (int i = 0; i < n; i++)
                y[i] += dt * dydt[i];
            break;
        }
        sim_clamp_stocks(s);
        sim_commit(s);
    }
}

/* ---- Dormand-Prince 5(4) ---- */

/* The Butcher tableau of Dormand and Prince (1980): stage nodes, the stage matrix (row i has
 * i entries), the fifth-order weights (the last row of the matrix, so the last stage is the
 * next step's first) and the difference to the embedded fourth-order weights. */
static const double dp_c[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
static const double dp_a[7][6] = {
    {0},
    {1.0 / 5},
    {3.0 / 40, 9.0 / 40},
    {44.0 / 45, -56.0 / 15, 32.0 / 9},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
    {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84},
};
static const double dp_e[7] = {35.0 / 384 - 5179.0 / 57600,     0,
                               500.0 / 1113 - 7571.0 / 16695,  125.0 / 192 - 393.0 / 640,
                               -2187.0 / 6784 + 92097.0 / 339200, 11.0 / 84 - 187.0 / 2100,
                               -1.0 / 40};

/* One trial step of size h from y0 (derivative k[0]) at time t, the held inputs reading time
 * held: the new state in y (the stock slots), the stages in k[1..6] (k[6] is the derivative
 * at the new state). Returns the
 * error estimate in the tolerance-weighted RMS norm: <= 1 accepts the step. */
static double dp_try(sd_sim *s, double t, double h, double held, double *const k[7])
{
    const sd_model *m = s->m;
    const int n = m->nstocks;
    double *y = s->v + m->stock_base;
    for (int st = 1; st < 7; st++) {
        for (int i = 0; i < n; i++) {
            double acc = 0;
            for (int j = 0; j < st; j++)
                acc += dp_a[st][j] * k[j][i];
            y[i] = s->y0[i] + h * acc;
        }
        ig_stage(s, t + dp_c[st] * h, held, k[st]);
    }
    /* y holds the fifth-order solution: the last stage's weights are the b row */
    double sum = 0;
    for (int i = 0; i < n; i++) {
        double err = 0;
        for (int j = 0; j < 7; j++)
            err += dp_e[j] * k[j][i];
        err *= h;
        double scale = s->atol + s->rtol * fmax(fabs(s->y0[i]), fabs(y[i]));
        sum += (err / scale) * (err / scale);
    }
    double norm = n ? sqrt(sum / n) : 0;
    return isfinite(norm) ? norm : INFINITY;
}

/* ---- the adaptive methods' time grid ---- */

/* The adaptive methods march over the DT grid too: inputs that hold within a step (STEP,
 * PULSE, RAMP) change only at grid points, PREVIOUS looks one DT back, and rows are saved as
 * by the fixed-step methods. Between grid points the step size is the solver's own. The last
 * segment ends at the stop time when that is off the grid. */
static long ig_segments(const sd_sim *s)
{
    double last = s->start + (double)s->nsteps * s->dt;
    return last < s->stop - 1e-9 * fmax(1.0, fabs(s->stop)) ? s->nsteps + 1 : s->nsteps;
}

static double ig_grid_time(const sd_sim *s, long k)
{
    return k > s->nsteps ? s->stop : s->start + (double)k * s->dt;
}

enum { IG_MAX_SEGMENT_STEPS = 100000 }; /* accepted rk45 steps within one DT */

/* Integrates from t to target with Dormand-Prince steps; the inputs that hold within a step
 * read the segment's start. *h carries the step size from segment to segment. */
static int dp_segment(sd_sim *s, double t, double target, double *h, double *const k[7])
{
    const sd_model *m = s->m;
    const int n = m->nstocks;
    double *y = s->v + m->stock_base;
    const double held = t;
    long steps = 0;
    while (t < target) {
        if (++steps > IG_MAX_SEGMENT_STEPS) {
            /* a discontinuity the error control keeps refining (a flow that switches as a
             * stock crosses a value, say) would otherwise take hours */
            dg_error(s->d, m->path, 0, 0, NULL,
                     "rk45: more than %d steps between times %g and %g (the model may be "
                     "discontinuous or stiff: try --method cvode, or a fixed-step method)",
                     IG_MAX_SEGMENT_STEPS, held, target);
            return SD_ERUN;
        }
        /* the derivative at (t, y) is in the derivative slots: from sim_official or the last
         * stage of the previous step (same state, same held inputs, so the same values) */
        memcpy(s->y0, y, (size_t)n * sizeof(double));
        memcpy(k[0], s->v + m->deriv_base, (size_t)n * sizeof(double));
        for (int tries = 0;; tries++) {
            double step = *h;
            int last = 0; /* this try ends exactly on the segment's end */
            if (t + step >= target - 1e-12 * fmax(1.0, fabs(target))) {
                step = target - t;
                last = 1;
            }
            double err = dp_try(s, t, step, held, k);
            if (err <= 1.0) {
                double grow = err > 0 ? 0.9 * pow(err, -0.2) : 5.0;
                if (!last || step >= *h)
                    *h = step * fmin(5.0, fmax(0.2, grow));
                t = last ? target : t + step;
                if (sim_clamp_stocks(s) > 0)
                    sim_eval(s, t, held); /* the last stage no longer matches the state */
                break;
            }
            *h = step * fmax(0.2, 0.9 * pow(err, -0.2));
            if (!(*h > 1e-14 * fmax(1.0, fabs(t))) || tries > 1000) {
                dg_error(s->d, m->path, 0, 0, NULL,
                         "rk45: the step size fell below what double precision resolves at "
                         "time %g (the model may be stiff: try --method cvode)",
                         t);
                return SD_ERUN;
            }
        }
    }
    return SD_OK;
}

int ig_run_rk45(sd_sim *s)
{
    const long nst = s->m->nstocks + 1;
    double *k[7];
    for (int j = 0; j < 7; j++)
        k[j] = s->work + (2 + j) * nst; /* work[0] is y0, work[1] spare */
    const long nseg = ig_segments(s);
    double h = s->dt;
    for (long step = 0;; step++) {
        double t = ig_grid_time(s, step);
        int last = step >= nseg;
        int rc = sim_official(s, t, last || step % s->save_every == 0);
        if (rc != SD_OK || s->stopped || last)
            return rc;
        rc = dp_segment(s, t, ig_grid_time(s, step + 1), &h, k);
        if (rc != SD_OK)
            return rc;
        sim_commit(s);
    }
}

/* ---- CVODE ---- */

static int ig_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    sd_sim *s = user;
    const sd_model *m = s->m;
    memcpy(s->v + m->stock_base, N_VGetArrayPointer(y), (size_t)m->nstocks * sizeof(double));
    sim_eval(s, t, s->held_time);
    double *out = N_VGetArrayPointer(ydot);
    memcpy(out, s->v + m->deriv_base, (size_t)m->nstocks * sizeof(double));
    /* a non-negative stock at zero cannot drain further */
    const double *yv = N_VGetArrayPointer(y);
    for (int i = 0; i < m->nnonneg; i++) {
        int k = m->nonneg_stocks[i];
        if (yv[k] <= 0 && out[k] < 0)
            out[k] = 0;
    }
    for (int i = 0; i < m->nstocks; i++)
        if (!isfinite(out[i]))
            return 1; /* recoverable: CVODE retries with a smaller step */
    return 0;
}

/* CVODE's own messages would go to stderr; failures are reported with the flag's name. */
static void ig_quiet(int code, const char *module, const char *function, char *msg, void *user)
{
    (void)code;
    (void)module;
    (void)function;
    (void)msg;
    (void)user;
}

int ig_run_cvode(sd_sim *s)
{
    const sd_model *m = s->m;
    const int n = m->nstocks;
    SUNContext ctx = NULL;
    void *mem = NULL;
    N_Vector y = NULL;
    SUNMatrix A = NULL;
    SUNLinearSolver LS = NULL;
    int rc = SD_OK;
    const char *what = NULL;
    if (n > 0) {
        if (SUNContext_Create(NULL, &ctx) != 0) {
            what = "SUNContext_Create";
            goto fail;
        }
        y = N_VNew_Serial(n, ctx);
        if (!y) {
            what = "N_VNew_Serial";
            goto fail;
        }
        memcpy(N_VGetArrayPointer(y), s->v + m->stock_base, (size_t)n * sizeof(double));
        mem = CVodeCreate(s->method == SD_CVODE_ADAMS ? CV_ADAMS : CV_BDF, ctx);
        if (!mem || CVodeInit(mem, ig_rhs, s->start, y) != CV_SUCCESS ||
            CVodeSStolerances(mem, s->rtol, s->atol) != CV_SUCCESS ||
            CVodeSetUserData(mem, s) != CV_SUCCESS ||
            CVodeSetErrHandlerFn(mem, ig_quiet, NULL) != CV_SUCCESS ||
            CVodeSetMaxNumSteps(mem, 1000000) != CV_SUCCESS) {
            what = "CVodeInit";
            goto fail;
        }
        A = SUNDenseMatrix(n, n, ctx);
        LS = A ? SUNLinSol_Dense(y, A, ctx) : NULL;
        if (!LS || CVodeSetLinearSolver(mem, LS, A) != CV_SUCCESS) {
            what = "the dense linear solver";
            goto fail;
        }
    }

    const long nseg = ig_segments(s);
    for (long k = 0;; k++) {
        double t = ig_grid_time(s, k);
        int last = k >= nseg;
        rc = sim_official(s, t, last || k % s->save_every == 0);
        if (rc != SD_OK || s->stopped || last)
            goto done;
        if (n == 0) {
            sim_commit(s);
            continue;
        }
        double target = ig_grid_time(s, k + 1);
        s->held_time = t;
        /* held inputs and PREVIOUS values change at grid points: restart the solver's
         * history there */
        if (k > 0 && (m->held_inputs || m->ncommit > 0) && CVodeReInit(mem, t, y) != CV_SUCCESS) {
            what = "CVodeReInit";
            goto fail;
        }
        sunrealtype tret = t;
        int flag = CVodeSetStopTime(mem, target);
        if (flag == CV_SUCCESS)
            flag = CVode(mem, target, y, &tret, CV_NORMAL);
        if (flag < 0) {
            char *name = CVodeGetReturnFlagName(flag); /* malloc'd by SUNDIALS: ours to free */
            dg_error(s->d, m->path, 0, 0, NULL, "CVODE failed at time %g: %s", tret,
                     name ? name : "?");
            free(name);
            rc = SD_ERUN;
            goto done;
        }
        memcpy(s->v + m->stock_base, N_VGetArrayPointer(y), (size_t)n * sizeof(double));
        if (sim_clamp_stocks(s) > 0) {
            /* a drained stock was set to zero: the solver must start again from there */
            memcpy(N_VGetArrayPointer(y), s->v + m->stock_base, (size_t)n * sizeof(double));
            if (CVodeReInit(mem, target, y) != CV_SUCCESS) {
                what = "CVodeReInit";
                goto fail;
            }
        }
        /* PREVIOUS takes the step's start values after the step, as in the other methods:
         * within the step it still reads those of one DT earlier */
        sim_commit(s);
    }

fail:
    dg_error(s->d, m->path, 0, 0, NULL, "cannot set up CVODE (%s)", what ? what : "?");
    rc = SD_ERUN;
done:
    if (LS)
        SUNLinSolFree(LS);
    if (A)
        SUNMatDestroy(A);
    if (y)
        N_VDestroy(y);
    if (mem)
        CVodeFree(&mem);
    if (ctx)
        SUNContext_Free(&ctx);
    return rc;
}
