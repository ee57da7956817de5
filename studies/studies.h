/* studies.h: the one public header of SIMPLE's studies library, many runs of one model (prefix
 * sd_, as every public header's; the library's private symbols carry st_).
 *
 * A study runs one compiled model again and again with other values: a Monte Carlo
 * sensitivity study described by a Vensim sensitivity control file (.vsc), or a batch of cases
 * from a CSV file. Its pieces are usable alone (calibration builds on the runner and the
 * distributions):
 *   random streams   one per run, from the seed and the run's number (rng.c)
 *   distributions    Vensim's twelve sensitivity distributions (dist.c)
 *   control files    Vensim's .vsc, every error at FILE:LINE:COLUMN (control.c)
 *   samples          the values run k takes: methods M, U, L, G, F (sample.c)
 *   statistics       mean, sd and percentiles over runs (stats.c)
 *   runner           tasks over threads, one simulation each, and MPI ranks (runner.c, mpi.c)
 *   sensitivity      sample, runner and statistics together (sensitivity.c)
 *   batch            cases from a CSV file, their peaks (batch.c)
 * Built on the engine's public header alone. Nothing here prints, exits or writes a file:
 * results come back in memory for the caller to write; the study's own inputs (control, sample
 * and case files) are the only files it reads. Run k depends only on the seed and k, so a
 * study's results are the same bit for bit whatever the number of threads or MPI ranks.
 * GSL's error handler must be off (gsl_set_error_handler_off), as for sd_modes.
 */
#ifndef SIMPLE_STUDIES_H
#define SIMPLE_STUDIES_H

#include <stddef.h>
#include <stdint.h>

#include "simple.h"

/* Status codes beside the engine's SD_* ones. */
enum {
    SD_ESTOPPED = -10, /* the progress callback asked the study to stop (an interrupt) */
    SD_EMPI = -11,     /* MPI failed */
};

/* ==== random streams (rng.c) ==== */
/* A stream of uniform numbers named by two integers: the study's seed and a stream number
 * (the run). SplitMix64 used as a counter-based generator, so a stream needs no state beyond
 * its key and count, and streams of different runs never depend on each other. */
typedef struct {
    uint64_t key; /* from the seed and the stream number */
    uint64_t n;   /* numbers drawn */
} sd_rng;

void sd_rng_seed(sd_rng *r, uint64_t seed, uint64_t stream);
double sd_rng_uniform(sd_rng *r); /* in [0, 1), 53 random bits */

/* ==== distributions (dist.c) ==== */
/* Vensim's sensitivity distributions, in its argument orders (the sensitivity forms take no
 * seed). After min and max: */
typedef enum {
    SD_RANDOM_UNIFORM = 0,       /* (min, max) */
    SD_RANDOM_NORMAL,            /* (min, max, mean, sd) */
    SD_RANDOM_TRIANGULAR,        /* (min, max, start, peak, end) */
    SD_RANDOM_EXPONENTIAL,       /* (min, max, shift, stretch): mean 1 before stretching */
    SD_RANDOM_GAMMA,             /* (min, max, order, shift, stretch): mean 1 */
    SD_RANDOM_BETA,              /* (min, max, alpha, beta, shift, stretch) */
    SD_RANDOM_BINOMIAL,          /* (min, max, p, n, shift, stretch) */
    SD_RANDOM_NEGATIVE_BINOMIAL, /* (min, max, p, n, shift, stretch): trials for n successes */
    SD_RANDOM_POISSON,           /* (min, max, mean, shift, stretch) */
    SD_RANDOM_WEIBULL,           /* (min, max, shape, shift, stretch): mean 1 */
    SD_RANDOM_LOOKUP,            /* (min, max, table, shift, stretch): the table is the density */
    SD_VECTOR,                   /* (min, max, increment): min, min + increment, ... up to max */
    SD_NDISTS
} sd_dist_kind;

typedef struct {
    sd_dist_kind kind;
    double min, max;        /* every value lies in [min, max] */
    double a, b, c;         /* the kind's own arguments, in Vensim's order (above) */
    double shift, stretch;  /* value = draw * stretch + shift (0 and 1 for the kinds without) */
    int n;                  /* RANDOM_LOOKUP: the density's points */
    double *x, *y, *cum;    /* RANDOM_LOOKUP: the points and the area up to each (owned) */
} sd_dist;

/* "RANDOM_UNIFORM", ..., "VECTOR". */
const char *sd_dist_name(sd_dist_kind kind);
/* The kind a name means, written with spaces or underscores, in any case; -1 for none. */
int sd_dist_parse(const char *name);
/* Its arguments as Vensim writes them, "min, max, mean, sd". */
const char *sd_dist_synopsis(sd_dist_kind kind);
/* Sets *out from the numbers of a call, min and max first (a RANDOM_LOOKUP's table is given
 * apart, as its n points tx, ty, which are copied). Returns 0, 1 when min >= max (Vensim then
 * ignores the line; err says so), or -1 with the reason in err. */
int sd_dist_init(sd_dist *out, sd_dist_kind kind, const double *args, int nargs,
                 const double *tx, const double *ty, int tn, char *err, size_t errsize);
void sd_dist_free(sd_dist *d);
/* A copy of src into *out (a lookup's points copied); 0, or -1 when out of memory. */
int sd_dist_copy(sd_dist *out, const sd_dist *src);
/* A random value: a draw, stretched and shifted, drawn again while outside [min, max], and a
 * uniform number on [min, max] when SD_DIST_TRIES draws all fell outside. VECTOR has none: its
 * values are sd_vector_value's. */
enum { SD_DIST_TRIES = 1000 };
double sd_dist_draw(const sd_dist *d, sd_rng *r);
/* The value at probability u (0 <= u < 1) of the distribution truncated to [min, max] (the
 * inverse of its cumulative distribution): the Latin methods' sampling. */
double sd_dist_quantile(const sd_dist *d, double u);
/* VECTOR: how many values it has, and the j-th (j counted modulo that). */
long sd_vector_count(const sd_dist *d);
double sd_vector_value(const sd_dist *d, long j);

/* ==== control files (control.c) ==== */
/* Vensim's sensitivity methods. */
typedef enum {
    SD_SENS_MULTIVARIATE = 0, /* M: every parameter drawn in every run */
    SD_SENS_UNIVARIATE,       /* U: one parameter at a time, the others at their model values */
    SD_SENS_LATIN_HYPERCUBE,  /* L: each parameter's range cut in runs strata of equal probability,
                            each stratum taken once */
    SD_SENS_LATIN_GRID,       /* G: every combination of runs equal-probability divisions */
    SD_SENS_FROM_FILE,        /* F: the values of a tab-separated file, a row per run */
} sd_sens_method;

/* 'M', 'U', 'L', 'G', 'F'; parse takes either case and returns -1 for anything else. */
char sd_sens_method_letter(sd_sens_method m);
int sd_sens_method_parse(int letter);

/* One parameter line: name=DISTRIBUTION(args). */
typedef struct {
    char *name;      /* the constant or element, as written */
    sd_dist dist;    /* its distribution (a lookup's table still unread when table is set) */
    char *table;     /* RANDOM_LOOKUP naming a graphical function of the model, or NULL */
    int line, col;   /* where the line is, for messages */
} sd_control_param;

typedef struct {
    char *path;                /* the file, for messages and the F method's file */
    long runs;                 /* runs (M, L), runs per parameter (U), divisions (G);
                                  default 200 */
    sd_sens_method method;     /* default M */
    int64_t seed;              /* default 1234; 0: the caller picks one */
    char *file;                /* F: the sample file, relative to the control file's folder,
                                  or NULL */
    int warnings;              /* Vensim's warnings flag, kept for the caller */
    int header_line;           /* the line of the first line's settings, 0 when absent */
    sd_control_param *params;  /* the parameter lines, in order */
    int nparams;               /* how many */
    int capparams;             /* allocated (SD_GROW) */
} sd_control;

/* Reads a control file (sd_read_file): an optional first line "runs,method,seed,file,warnings"
 * (any field may be empty), then one name=DISTRIBUTION(args) a line; # starts a comment; lines
 * end at LF, CRLF or CR. Every error is recorded in d at FILE:LINE:COLUMN; on success *out is
 * the caller's (sd_control_free). SD_OK, SD_EMODEL (bad lines, or a file past SD_FILE_MAX),
 * SD_EIO (unreadable), SD_ENOMEM. */
int sd_control_read(const char *path, sd_control **out, sd_diags *d);
/* The same from len bytes of text, named name in messages. */
int sd_control_parse(const char *text, size_t len, const char *name, sd_control **out,
                     sd_diags *d);
void sd_control_free(sd_control *c);

/* ==== samples (sample.c) ==== */
/* Which value each parameter takes in each run: an immutable object, shared by threads. */
typedef struct sd_sample sd_sample;

/* The sample c describes, on model m (c's runs, method and seed as they are now: a caller
 * overrides them first). Checks every name against m (a constant or an element; a lookup's
 * table a graphical function), reads the F method's file, and lays out the Latin methods.
 * Errors at the control file's lines. SD_OK with *out the caller's (sd_sample_free), SD_EMODEL,
 * SD_EIO, SD_ENOMEM. */
int sd_sample_new(const sd_control *c, const sd_model *m, sd_sample **out, sd_diags *d);
void sd_sample_free(sd_sample *s);
long sd_sample_runs(const sd_sample *s);   /* runs of the study */
int sd_sample_params(const sd_sample *s);  /* parameters */
const char *sd_sample_name(const sd_sample *s, int p);
/* The first output column of parameter p and how many (a whole array: all its elements). */
int sd_sample_columns(const sd_sample *s, int p, int *count);
/* Parameter p's model value (its first element's, for an array). */
double sd_sample_base(const sd_sample *s, int p);
/* Run k's value of every parameter into values (sd_sample_params of them), NaN where the run
 * keeps the model's value (U: the parameters not varied; F: an empty first cell): the same
 * for a given seed and k whatever else runs. */
void sd_sample_row(const sd_sample *s, long k, double *values);
/* The method, seed and model the sample was made with. */
sd_sens_method sd_sample_method(const sd_sample *s);
int64_t sd_sample_seed(const sd_sample *s);
const sd_model *sd_sample_model(const sd_sample *s);
/* The parameters' names as an array, for sd_runner_options.vary (valid while s lives). */
const char *const *sd_sample_vary_names(const sd_sample *s);

/* ==== statistics (stats.c) ==== */
enum {
    SD_STAT_MEAN, SD_STAT_SD, SD_STAT_MIN, SD_STAT_P2_5, SD_STAT_P25, SD_STAT_P50, SD_STAT_P75,
    SD_STAT_P97_5, SD_STAT_MAX, SD_NSTATS
};
/* "mean", "sd", "min", "p2.5", "p25", "p50", "p75", "p97.5", "max". */
const char *sd_stat_name(int stat);
/* The statistics of x[0..n-1] into out (SD_NSTATS values): the mean, the sample standard
 * deviation (n - 1; NaN for n < 2), and the percentiles by linear interpolation between order
 * statistics (p: x(h) at h = (n - 1) p, counted from 0), min and max being p = 0 and 1; all
 * NaN for n = 0. scratch holds n doubles; x is left as it is. */
void sd_stats(const double *x, int n, double *scratch, double *out);
/* The p-quantile (0 <= p <= 1) of sorted[0..n-1] as above. */
double sd_percentile(const double *sorted, int n, double p);

/* ==== the runner (runner.c, mpi.c) ==== */
/* MPI, when the program was built with it and started by mpirun (or another MPI launcher):
 * sd_mpi_init starts it (once, before any thread) and sd_mpi_finalize ends it; both do nothing
 * otherwise, and a study then runs in this process alone. */
int sd_mpi_init(int *argc, char ***argv); /* SD_OK or SD_EMPI */
void sd_mpi_finalize(void);
int sd_mpi_built(void);  /* 1 when built with MPI */
int sd_mpi_rank(void);   /* this process's rank; 0 without MPI */
int sd_mpi_ranks(void);  /* how many; 1 without MPI */
/* Every rank gets rank 0's *v (all ranks call it; nothing to do without MPI). */
int sd_mpi_share(int64_t *v); /* SD_OK or SD_EMPI */

/* The output columns a study keeps: cols[0..ncols-1] when cols is not NULL, else the model's
 * outputs (sd_model_var_is_output), else every column. Returns how many, into *out
 * (malloc'd), or -1 when out of memory. */
int sd_study_columns(const sd_model *m, const int *cols, int ncols, int **out);

/* A pool of worker threads, each with its own simulation of one model, that runs numbered
 * tasks. Under MPI task k belongs to rank k mod ranks, and the results are gathered on rank 0.
 * The simulations are made once and kept: a task starts from sd_sim_reset. */
typedef struct sd_runner sd_runner;

typedef struct {
    int jobs;                 /* threads in this process; 0 = the cores it may use (those
                                 of its node shared among the node's ranks) */
    sd_sim_options sim;       /* every simulation's options */
    const char *const *vary;  /* names every simulation declares with sd_sim_vary */
    int nvary;
    /* Called on a simulation after each reset to the model's values, before its task or a
     * study's base run: the settings every run shares (the command line's --set and the
     * parts' constants). NULL: none. From worker threads: it may change only s. SD_OK, or
     * the reason in d; sd_runner_new calls it once first, so that a bad name is said there. */
    int (*prepare)(void *user, sd_sim *s, sd_diags *d);
    void *prepare_user;
} sd_runner_options;

/* A task: run k on simulation s (reset to the model's values), keeping what it needs in
 * record (the runner's, zeroed). Returns SD_OK or the run's failure, with the reason in d.
 * Called from worker threads: it may touch only s, record and what user holds read-only. */
typedef int (*sd_task_fn)(void *user, sd_sim *s, long k, void *record, sd_diags *d);
/* Called after each task this process finishes (from a worker thread, one at a time) with
 * how many it has finished of how many it has; nonzero asks every rank to stop. */
typedef int (*sd_progress_fn)(void *user, long done, long total);

/* Makes the pool for model m (which must outlive it). SD_OK with *out the caller's, SD_EMODEL
 * (a bad vary name, in d), SD_ENOMEM. */
int sd_runner_new(const sd_model *m, const sd_runner_options *o, sd_runner **out, sd_diags *d);
void sd_runner_free(sd_runner *r);
int sd_runner_jobs(const sd_runner *r);
/* Worker i's simulation, for a run made outside the tasks (a study's base run). */
sd_sim *sd_runner_sim(sd_runner *r, int i);
/* s (one of r's) back to the model's values, then the options' prepare: SD_OK or its status. */
int sd_runner_reset(const sd_runner *r, sd_sim *s, sd_diags *d);
/* Runs tasks 0 .. n-1. records holds n records of size bytes; status[k] gets task k's return
 * and messages[k] its first diagnostic when it failed (malloc'd; NULL otherwise). When it
 * returns SD_OK, every entry is filled on rank 0 (the others hold their own). Returns SD_OK,
 * SD_ESTOPPED when the progress callback stopped it on some rank, SD_ENOMEM or SD_EMPI. */
int sd_runner_map(sd_runner *r, long n, size_t size, void *records, int *status,
                  char **messages, sd_task_fn fn, void *user, sd_progress_fn progress,
                  void *progress_user);

/* ==== the sensitivity study (sensitivity.c) ==== */
typedef struct {
    const int *cols;           /* output columns to keep, ncols of them; NULL: the model's
                                  outputs (sd_model_var_is_output), or every column */
    int ncols;
    sd_progress_fn progress;   /* may be NULL */
    void *progress_user;
} sd_sens_options;

typedef struct {
    long nruns;             /* runs */
    long nfailed;           /* runs that failed */
    int nparams;            /* the sample's parameters */
    double *params;         /* nruns * nparams: parameter p's value in run k at k * nparams + p */
    int nvars;              /* kept columns */
    int *cols;              /* their output columns (sd_model_var_name) */
    int nrows;              /* save times, the base run's */
    double *times;          /* nrows */
    double *series;         /* nruns * nrows * nvars: variable v at row i of run k at
                               (k * nrows + i) * nvars + v; NaN past a failed run's last row */
    double *peaks;          /* nruns * nvars * 3: largest, smallest value, time of the largest
                               |value| (the first); NaN for a failed run */
    int *status;            /* nruns: SD_OK or the run's failure */
    char **messages;        /* nruns: why a run failed (its first diagnostic), else NULL */
    double *stats;          /* nrows * nvars * SD_NSTATS over the runs that did not fail:
                               statistic s of variable v at row i at
                               (i * nvars + v) * SD_NSTATS + s */
    int complete;           /* 1 where every run's results are (MPI rank 0; always without) */
} sd_sens_result;

/* Runs the sample's runs on the runner (of the sample's model, its simulations declaring
 * sd_sample_vary_names varying): first a base run with the model's values
 * (the save times; it also compiles the native code every run then shares), then every run,
 * then the statistics. A run that fails is recorded and the others go on. SD_OK with *out the
 * caller's (sd_sens_free); SD_ERUN when the base run fails (in d); SD_ESTOPPED; SD_ENOMEM. */
int sd_sensitivity(const sd_sample *sample, sd_runner *runner, const sd_sens_options *o,
                   sd_sens_result **out, sd_diags *d);
void sd_sens_free(sd_sens_result *r);

/* ==== batches of cases (batch.c) ==== */
/* What a case sets: constants and tables, built by the case reader and by the caller's
 * expansion of the columns it does not know. */
typedef struct sd_case_settings sd_case_settings;
/* Adds a constant (a name sd_sim_set takes) or a table (copied) to s. SD_OK, SD_EMODEL (the
 * model has no such constant or table: message in d at where), SD_ENOMEM. */
int sd_case_constant(sd_case_settings *s, const char *name, double value, const char *where,
                     sd_diags *d);
int sd_case_table(sd_case_settings *s, const char *name, const double *x, const double *y,
                  int n, const char *where, sd_diags *d);

/* A column PREFIX:NAME (mount:base, gf:input vz) of the cases file: the caller turns the
 * cell's text into settings. where is "FILE:LINE:COLUMN" of the cell, dir the cases file's
 * folder (for file names in cells). SD_OK or SD_EMODEL with a message in d. */
typedef int (*sd_case_expand_fn)(void *user, const char *prefix, const char *name,
                                 const char *cell, const char *where, const char *dir,
                                 sd_case_settings *out, sd_diags *d);

typedef struct sd_cases sd_cases;
/* Reads a cases file: a header row "case" then one column per override (a constant or an
 * element by name, or PREFIX:NAME for expand), then one row per case: its name, then per
 * column a value, or nothing to keep the model's. Comma- or tab-separated, "quoted" cells
 * allowed, # comments and blank lines skipped. Every error at FILE:LINE:COLUMN. SD_OK with
 * *out the caller's (sd_cases_free), SD_EMODEL, SD_EIO, SD_ENOMEM. */
int sd_cases_read(const char *path, const sd_model *m, sd_case_expand_fn expand, void *user,
                  sd_cases **out, sd_diags *d);
void sd_cases_free(sd_cases *c);
int sd_cases_count(const sd_cases *c);
const char *sd_cases_name(const sd_cases *c, int i);
/* Every constant and table some case sets, for sd_runner_options.vary; valid while c lives. */
const char *const *sd_cases_vary(const sd_cases *c, int *n);
/* Applies case i to s (after sd_sim_reset). SD_OK or the engine's status, with d. */
int sd_cases_apply(const sd_cases *c, int i, sd_sim *s, sd_diags *d);

typedef struct {
    const int *cols;          /* output columns whose peaks to keep; NULL: the model's outputs,
                                 or every column */
    int ncols;
    sd_progress_fn progress;  /* may be NULL */
    void *progress_user;
} sd_batch_options;

typedef struct {
    int ncases;             /* cases */
    int nfailed;            /* cases whose run failed */
    int nvars;              /* kept columns */
    int *cols;              /* their output columns */
    double *peaks;          /* ncases * nvars * 2: largest and smallest value of variable v in
                               case i at (i * nvars + v) * 2; NaN when the case failed */
    int *status;            /* ncases: SD_OK or the run's failure */
    char **messages;        /* why a case failed, else NULL */
    int complete;           /* as sd_sens_result's */
} sd_batch_result;

/* Runs every case on the runner (whose simulations declare sd_cases_vary). SD_OK with *out
 * the caller's (sd_batch_free), SD_ESTOPPED, SD_ENOMEM. */
int sd_batch(const sd_cases *c, sd_runner *runner, const sd_batch_options *o,
             sd_batch_result **out, sd_diags *d);
void sd_batch_free(sd_batch_result *r);

/* ==== calibration: fitting a model to measured data (payoff.c, optcontrol.c, calibrate.c,
 * validity.c) ==== */
/* As Vensim calibrates: a payoff definition (.vpd) says which model variables are compared with
 * which data columns and how much each counts; an optimization control file (.voc) says which
 * constants are searched, within which bounds, and how. The search maximises the payoff. */

/* One element of a calibration payoff: the model variable, the data column it is compared
 * with, and its weight (1/sigma of the measurement error makes the payoff -chi^2). */
typedef struct {
    char *var;         /* the model variable or element, as written */
    char *column;      /* the data column, as written (the variable's name when not given) */
    double weight;     /* the weight; NaN when weight_name gives it */
    char *weight_name; /* a model constant whose value is the weight, or NULL */
    int line;          /* where the element is, for messages */
} sd_payoff_elem;

typedef struct {
    char *path;          /* the file, for messages */
    sd_payoff_elem *e;   /* the elements, in order */
    int n;               /* how many */
    int cap;             /* allocated (SD_GROW) */
} sd_payoff;

/* Reads a payoff definition (sd_read_file): Vensim's calibration form, a type line "*C" (or
 * "*Calibration") then one element a line, "variable/weight" or "variable|data column/weight"
 * (a weight a number or a model constant's name; no weight: 1). A policy payoff ("*P") is
 * refused: SIMPLE calibrates only. Every error at FILE:LINE:COLUMN. SD_OK with *out the
 * caller's (sd_payoff_free), SD_EMODEL, SD_EIO, SD_ENOMEM. */
int sd_payoff_read(const char *path, sd_payoff **out, sd_diags *d);
/* The same from len bytes of text, named name in messages. */
int sd_payoff_parse(const char *text, size_t len, const char *name, sd_payoff **out,
                    sd_diags *d);
void sd_payoff_free(sd_payoff *p);

/* A payoff bound to a model and to measured data: for each element the model's column and
 * the data's points (time, value; missing cells left out), ready to be computed from a run.
 * Immutable once made: shared by threads. */
typedef struct sd_fit sd_fit;

/* Binds payoff p to model m and the data table (read from data_path, named in messages, by
 * sd_csv_read_flags with SD_CSV_EMPTY: an empty cell is a missing value): the data's time
 * column is the one called "time" (any case), else the first; each element's variable must be
 * a column of m and its data column one of the table.
 * Data times outside the run's [start, stop] (m's sim specs overridden by o, NULL: none) are
 * left out with a note. SD_OK with *out the caller's (sd_fit_free); SD_EMODEL with every
 * problem in d; SD_ENOMEM. */
int sd_fit_new(const sd_model *m, const sd_sim_options *o, const sd_payoff *p,
               const sd_csv *data, const char *data_path, sd_fit **out, sd_diags *d);
void sd_fit_free(sd_fit *f);
const sd_model *sd_fit_model(const sd_fit *f);
long sd_fit_points(const sd_fit *f); /* data points compared, over every element */
/* The simulation options the fit's runs need (o, or the defaults, with the save interval
 * made the time step: the model is interpolated between its steps). */
void sd_fit_sim_options(const sd_fit *f, sd_sim_options *out);
/* Runs s as it is set and computes the payoff, -sum over elements and data points of
 * (weight * (data - model))^2, the model linearly interpolated between its saved rows at each
 * data time. SD_OK with *payoff; SD_ERUN when the run fails (in d); SD_ENOMEM. */
int sd_fit_run(const sd_fit *f, sd_sim *s, double *payoff, sd_diags *d);
/* The same, keeping each weighted error, weight * (data - model), into errors
 * (sd_fit_points of them: element after element, each in its data's order); payoff may be
 * NULL. The payoff is minus the sum of their squares. */
int sd_fit_errors(const sd_fit *f, sd_sim *s, double *errors, double *payoff, sd_diags *d);

/* A "measured" record with a known answer, for trying a calibration before the test data
 * come (or checking what a set of channels can identify): simulation s of model m, run as it
 * is set (its constants, its stop, its save interval: one row of the record per saved row),
 * and at each row each element of p's variable plus Gaussian noise of standard deviation
 * 1 / weight (the measurement error a weight of 1/sigma stands for; a weight given as a
 * constant's name takes the model's value), drawn by GSL's gsl_ran_gaussian from the studies'
 * random stream of seed (sd_rng_seed(seed, 0)), row after row, element after element. The
 * columns are "time" (each row's time to 12 digits, as a clock writes it) and each element's
 * data column (its variable's name when p maps none), as sd_fit_new reads them back.
 * SD_OK with *out the caller's (sd_csv_free); SD_EMODEL (a variable m lacks, a weight not
 * above 0, a data column named twice or "time": at the payoff's lines in d); SD_ERUN;
 * SD_ENOMEM. */
int sd_synthetic(const sd_model *m, const sd_payoff *p, sd_sim *s, unsigned long seed,
                 sd_csv **out, sd_diags *d);

/* One searched constant of an optimization control file. */
typedef struct {
    char *name;     /* the constant, element or whole array (each element then takes the value) */
    double min;     /* the bounds: min <= value <= max */
    double max;
    char *min_name; /* a bound given as a model constant's name (NaN in min, max until
                       sd_voc_bind puts the constant's value there), else NULL */
    char *max_name;
    double start;   /* the starting value; NaN: the model's (until sd_voc_bind) */
    int line;       /* where it is, for messages */
    int first;      /* sd_voc_bind: its first output column, and how many */
    int count;
} sd_calib_param;

typedef enum { SD_VOC_SENS_OFF = 0, SD_VOC_PAYOFF_VALUE, SD_VOC_PAYOFF_PERCENT } sd_voc_sens;
typedef enum { SD_VOC_START_OFF = 0, SD_VOC_START_RANDOM } sd_voc_start;

typedef struct {
    char *path;             /* the file, for messages */
    int optimize;           /* :OPTIMIZER=POWELL (1, the default) or OFF (0) */
    sd_voc_sens sensitivity;/* :SENSITIVITY=OFF (the default), PAYOFF_VALUE or PAYOFF_PERCENT */
    double sens_value;      /* the payoff's fall that bounds an interval (4), or its percent */
    double tolerance;       /* :FRACTIONAL_TOLERANCE (0.0003): the search stops when a step
                               changes every parameter by less than this fraction of its range */
    long max_iterations;    /* :MAX_ITERATIONS (1000): simulations one search may make */
    sd_voc_start multiple_start; /* :MULTIPLE_START=OFF or RANDOM */
    long restart_max;       /* :RESTART_MAX: searches from random starts after the first
                               (0, Vensim's "until stopped", is made SD_CALIB_RESTARTS) */
    int64_t seed;           /* :SEED (1): the random starts' stream */
    sd_calib_param *params; /* the searched constants, in file order */
    int nparams;
    int capparams;          /* allocated (SD_GROW) */
    const char **names;     /* nparams: the names (sd_voc_names) */
} sd_voc;

enum { SD_CALIB_RESTARTS = 10 }; /* random restarts when the file says 0 */

/* Reads an optimization control file: options ":KEYWORD=value" first (capitals and blanks do
 * not count, a keyword may be cut to its first four letters; the last of repeated ones wins),
 * comments in braces {...} anywhere, ":COMMENT ..." lines, then one searched constant a line,
 * "min <= name = start <= max" or "min <= name <= max", read by the engine's sd_bound_parse
 * (a bound may be a model constant's name: its model value, set by sd_voc_bind). An unknown
 * keyword or value is an error at FILE:LINE:COLUMN; Vensim's keywords SIMPLE has no use for
 * get a note. SD_OK with *out the caller's (sd_voc_free), SD_EMODEL, SD_EIO, SD_ENOMEM. */
int sd_voc_read(const char *path, sd_voc **out, sd_diags *d);
int sd_voc_parse(const char *text, size_t len, const char *name, sd_voc **out, sd_diags *d);
/* Checks every name against model m (a constant, an element or a whole array of constants),
 * turns bounds given as names into the model's values and fills in the model's value where no
 * start is given; a start outside its bounds is an error. SD_OK or SD_EMODEL. */
int sd_voc_bind(sd_voc *c, const sd_model *m, sd_diags *d);
void sd_voc_free(sd_voc *c);
/* The names, for sd_runner_options.vary (valid while c lives). */
const char *const *sd_voc_names(const sd_voc *c);
/* Sets value[p] for every parameter p of c on s (every element of a whole array). SD_OK, or
 * SD_EMODEL when a name is no constant of s's model. */
int sd_voc_apply(const sd_voc *c, sd_sim *s, const double *value, sd_diags *d);

/* How a calibration searches and what it reports. */
typedef enum { SD_OPTIM_PRAXIS = 0, SD_OPTIM_BOBYQA, SD_OPTIM_NELDERMEAD } sd_optimizer;
typedef enum { SD_INTERVALS_PROFILE = 0, SD_INTERVALS_FIXED } sd_interval_mode;
const char *sd_optimizer_name(sd_optimizer o); /* "praxis", "bobyqa", "neldermead" */
int sd_optimizer_parse(const char *name);      /* -1 for none */

/* After each simulation of the search (not of the intervals): the best payoff so far, the
 * simulations so far, the search (0 the first, then each random restart) and how many there
 * will be. Nonzero stops the calibration (SD_ESTOPPED). Called from the caller's thread. */
typedef int (*sd_calib_progress_fn)(void *user, double best, long sims, int start, int starts);

typedef struct {
    sd_optimizer optimizer;         /* the search's algorithm */
    sd_interval_mode intervals;     /* the other parameters re-optimised or held */
    sd_calib_progress_fn progress;  /* may be NULL */
    void *progress_user;
    sd_progress_fn interval_progress; /* after each side of an interval (a worker's thread, one
                                         at a time): sides done of 2 nparams; may be NULL */
    void *interval_progress_user;
} sd_calib_options;

/* Where a parameter's value or an interval's end lies. */
typedef enum {
    SD_AT_INSIDE = 0, /* inside the bounds (an interval's end: where the payoff fell by the
                         sensitivity value) */
    SD_AT_LOWER,      /* at the lower bound (an interval's end: the payoff had not fallen by
                         the value there; the interval is cut by the bound) */
    SD_AT_UPPER,      /* at the upper bound (likewise) */
} sd_at;

typedef struct {
    int nparams;         /* the control file's parameters */
    double *best;        /* nparams: the best values found */
    sd_at *best_at;      /* nparams: whether a best value lies on a bound */
    double payoff;       /* the best payoff, 0 for a perfect fit, never positive */
    double start_payoff; /* the payoff at the control file's starting values */
    long simulations;    /* of the search (the intervals' come after) */
    int starts;          /* searches made: 1 + the random restarts */
    int converged;       /* 1 when the last search met its tolerance, 0 when it stopped at
                            MAX_ITERATIONS */
    long ntrace;         /* iterations of the search: simulations that improved the best */
    double *trace;       /* ntrace rows of 3 + nparams: simulation, search, payoff, values */
    int have_intervals;  /* 1 when the intervals were computed (SENSITIVITY not OFF) */
    double fall;         /* the payoff's fall that bounds them */
    double *lower;       /* nparams: each interval's ends */
    double *upper;
    sd_at *lower_at;     /* nparams: SD_AT_INSIDE where the payoff fell by `fall`, else the bound */
    sd_at *upper_at;
    long interval_simulations; /* the intervals' simulations */
} sd_calib_result;

/* Calibrates: the searched constants of c (bound to the fit's model) are found that maximise
 * the fit's payoff, from c's starts and, with MULTIPLE_START=RANDOM, from random points within
 * the bounds (stream c->seed, restart k), the best of all kept; then, unless SENSITIVITY is
 * OFF, each parameter's interval: on each side, the value where the payoff has fallen by the
 * sensitivity value from the best, found by a one-dimensional search with the other
 * parameters re-optimised at each value (SD_INTERVALS_PROFILE) or held at their best
 * (SD_INTERVALS_FIXED); the interval searches run as tasks on the runner's threads. The search
 * runs on the runner's first simulation. The runner's simulations must declare sd_voc_names
 * varying and be made with sd_fit_sim_options. Bounds are handled as docs/calibration.md
 * says: for PRAXIS, which searches without bounds, each parameter is a sine of a free
 * variable; BOBYQA and Nelder-Mead keep them themselves. SD_OK with *out the caller's
 * (sd_calib_free); SD_ERUN when the starting values' run fails; SD_ESTOPPED; SD_ENOMEM. */
int sd_calibrate(const sd_fit *f, const sd_voc *c, sd_runner *r, const sd_calib_options *o,
                 sd_calib_result **out, sd_diags *d);
void sd_calib_free(sd_calib_result *r);

/* ---- range of validity (validity.c) ---- */
/* Constraints on a run's saved outputs, "expression <= value" or "expression >= value" a line
 * ('#' comments): the expression a summary over the run, MAX(x), MIN(x), MEAN(x), RMS(x),
 * INITIAL(x) or FINAL(x), of an expression x of the model's variables (by name: "cg
 * acceleration[z]"), numbers, + - * / and ABS(...); summaries may be combined with + - * / and
 * numbers. Names are checked against the model. */
typedef struct sd_constraints sd_constraints;
int sd_constraints_read(const char *path, const sd_model *m, sd_constraints **out, sd_diags *d);
int sd_constraints_parse(const char *text, size_t len, const char *name, const sd_model *m,
                         sd_constraints **out, sd_diags *d);
void sd_constraints_free(sd_constraints *c);
int sd_constraints_count(const sd_constraints *c);
const char *sd_constraints_text(const sd_constraints *c, int i); /* line i as written */
/* Runs s as it is set and computes every constraint's value (its left side) into values
 * (sd_constraints_count of them) and whether all hold (*ok). SD_OK, SD_ERUN, SD_ENOMEM. */
int sd_constraints_run(const sd_constraints *c, sd_sim *s, double *values, int *ok,
                       sd_diags *d);

typedef struct {
    int nparams;
    double *best;       /* the calibrated values the ranges are around */
    double *lower;      /* nparams: the widest interval around best where every constraint */
    double *upper;      /*   holds, the others at their best values (within the bounds) */
    int *lower_by;      /* nparams: the constraint that fails just past the end, or -1 when the
                           end is the parameter's bound */
    int *upper_by;
    int nconstraints;
    double *at_best;    /* nconstraints: each constraint's value at the calibrated values */
    int holds;          /* 1 when every constraint holds at the calibrated values (else the
                           ranges are empty: lower = upper = best) */
    long simulations;
} sd_validity_result;

/* For each parameter of c, the range of validity around best (c's bounds as limits): from
 * best outwards in steps, then by bisection to within c's tolerance of the range, the first
 * value where a constraint fails, the other parameters held at best. Runs as tasks on the
 * runner (its simulations as for sd_calibrate). SD_OK with *out the caller's
 * (sd_validity_free), SD_ERUN when the run at best fails, SD_ESTOPPED, SD_ENOMEM. */
int sd_validity(const sd_constraints *k, const sd_voc *c, const double *best, sd_runner *r,
                sd_progress_fn progress, void *progress_user, sd_validity_result **out,
                sd_diags *d);
void sd_validity_free(sd_validity_result *r);

#endif
