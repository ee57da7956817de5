/* sim.h: one simulation's state (prefix sim_), what modes.c reads of it.
 *
 * Everything a run touches is allocated in sd_sim_new; the integrators (integrate.h) and the
 * equilibrium solve (equilib.h) see it only as the system sim.c hands them. A simulation
 * belongs to one thread; the model it runs is shared.
 */
#ifndef SIMPLE_SIM_H
#define SIMPLE_SIM_H

#include <gsl/gsl_rng.h>

#include "model.h"
#include "native.h"

/* The buffers blocks ask for (bk_buffer), one per call that needs one: kept across runs. */
struct bk_heap {
    struct sim_buf {
        const double *owner; /* the state slot naming it (its address in v, which never moves) */
        double *p;           /* the doubles (malloc'd) */
        int cap;             /* how many */
    } *bufs;
    int n, cap;
};

struct sd_sim {
    const sd_model *m;     /* the compiled model (shared, read-only) */
    double *v;             /* value slots */
    double *params;        /* nslots: constants' values for the next run (defaults + --set) */
    double *stack;         /* VM stack */
    bk_ctx ctx;            /* time, dt and phase, seen by the builtins */
    vm_env env;            /* what the VM runs against */
    double start, stop, dt, saveper; /* effective specs */
    sd_method method;      /* effective method */
    double rtol, atol;     /* CVODE tolerances */
    double *work;          /* the integrator's scratch (ig_work_size) */
    double *pending;       /* ncommit: PREVIOUS sources as of the current step's start */
    double *row;           /* noutputs: the row handed to the caller */
    int *ix;               /* loop registers of the VM */
    double *solved;        /* nsolve: the equilibrium solve's result */
    double evals;          /* variable evaluations so far */
    unsigned long seed;    /* the random stream's seed, set again at every run */
    long nsteps;           /* fixed steps from start to stop */
    long save_every;       /* save a row every this many steps */
    sd_row_fn on_row;      /* caller's row callback */
    void *user;            /* its argument */
    sd_diags *d;           /* where a run failure is reported */
    int native_mode;       /* sd_native: asked for */
    int native_active;     /* evaluations run native.eval (only inside sd_sim_run) */
    int native_status;     /* NT_OK, or why the last run was interpreted */
    nt_code native;        /* loaded native code (kept for the next run), or none */
    nt_source native_src;  /* the source it was made from */
    nt_env native_env;     /* its callbacks into this simulation */
    double *native_run;    /* the values of the run native code computes once (nt_source.nrun) */
    int native_nrun;       /* doubles allocated there (SD_GROW) */
    int full_check;        /* the next finite check looks at every slot, not only the varying */
    double expected_runs;  /* runs one compiled object will serve, for AUTO (at least 1) */
    const xm_gf **gfs;     /* ngfs: the tables this simulation looks up (the model's or own) */
    xm_gf **own_gfs;       /* ngfs: tables sd_sim_set_gf made (malloc'd, points after each) */
    unsigned char *vary;   /* NULL until sd_sim_vary; then nslots + nvars + ngfs flags: */
    unsigned char *vary_var; /* inside vary: variables declared varying (or their tables) */
    unsigned char *vary_gf;  /* inside vary: tables declared varying */
    unsigned char *varying;  /* nslots: declared slots and all that follows from them */
    unsigned char *reach;    /* nvars: scratch of the closure */
    int vary_dirty;        /* a declaration since varying was last computed */
    bk_heap heap;          /* buffers of blocks whose state has no fixed size (bk_buffer) */
};

/* The initial state at rest, for analyses that linearise the free model (simple modes): the
 * initial values (and the equilibrium solve), then the initial-value program again at rest,
 * which stays on. y receives the stocks. */
int sim_initial_state_at_rest(sd_sim *s, double *y, sd_diags *d);

#endif
