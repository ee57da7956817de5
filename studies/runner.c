/* runner.c: numbered tasks over worker threads and MPI ranks (see studies.h).
 *
 * Each worker owns one simulation of the model, made once (with the study's sd_sim_vary
 * declarations) and kept for every map, so that its native code is loaded once. Under MPI,
 * task k belongs to rank k mod ranks; within a rank the workers take the next task from a
 * shared counter, so that a slow run does not hold the others up. A task's results go into
 * its own record, at its own place, and nothing is summed while tasks run: what the caller
 * computes from the records afterwards does not depend on who ran what. After the tasks, rank
 * 0 receives every other rank's records in task order (the MPI calls are the main thread's
 * only).
 */
#define _GNU_SOURCE /* sched_getaffinity: the cores a launcher bound this process to */
#include <pthread.h>
#include <sched.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ranks.h"
#include "studies.h"

struct sd_runner {
    const sd_model *m;       /* the model (the caller's) */
    int jobs;                /* workers */
    sd_sim **sims;           /* jobs: each worker's simulation */
    int (*prepare)(void *user, sd_sim *s, sd_diags *d); /* after each reset; NULL: none */
    void *prepare_user;
    /* the map in progress */
    pthread_mutex_t lock;    /* guards next, done, stop and the progress call */
    const long *todo;        /* the tasks of this rank, in order */
    long ntodo;
    long next;               /* the next task to take */
    long done;               /* tasks finished */
    int stop;                /* the progress callback asked to stop */
    size_t size;             /* bytes of a record */
    char *records;           /* the caller's */
    int *status;             /* the caller's */
    char **messages;         /* the caller's */
    sd_task_fn fn;           /* the task */
    void *user;              /* its argument */
    sd_progress_fn progress; /* may be NULL */
    void *progress_user;
};

/* The cores this process may use: those it is bound to when it is bound to fewer than the
 * machine has (a launcher's binding), else the machine's shared among this node's ranks. */
static int rn_default_jobs(void)
{
    int local = st_mpi_local_ranks(); /* collective under MPI: every rank asks, bound or not */
    long online = sysconf(_SC_NPROCESSORS_ONLN);
    if (online < 1)
        online = 1;
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0) {
        int mine = CPU_COUNT(&set);
        if (mine >= 1 && mine < online)
            return mine;
    }
    long jobs = online / local;
    return jobs >= 1 ? (int)jobs : 1;
}

int sd_runner_new(const sd_model *m, const sd_runner_options *o, sd_runner **out, sd_diags *d)
{
    *out = NULL;
    sd_runner *r = calloc(1, sizeof *r);
    if (!r)
        return SD_ENOMEM;
    r->m = m;
    r->prepare = o->prepare;
    r->prepare_user = o->prepare_user;
    r->jobs = o->jobs > 0 ? o->jobs : rn_default_jobs();
    r->sims = calloc((size_t)r->jobs, sizeof *r->sims);
    if (!r->sims || pthread_mutex_init(&r->lock, NULL) != 0) {
        free(r->sims);
        free(r);
        return SD_ENOMEM;
    }
    int rc = SD_OK;
    for (int i = 0; i < r->jobs && rc == SD_OK; i++) {
        r->sims[i] = sd_sim_new(m, &o->sim, d);
        if (!r->sims[i]) {
            rc = sd_diags_errors(d) ? SD_EMODEL : SD_ENOMEM;
            break;
        }
        /* one worker reports a bad name; the others would only repeat it */
        for (int k = 0; k < o->nvary && rc == SD_OK; k++)
            rc = sd_sim_vary(r->sims[i], o->vary[k], i == 0 ? d : NULL);
    }
    if (rc == SD_OK && r->prepare) /* a bad --set is said once, before any run */
        rc = sd_runner_reset(r, r->sims[0], d);
    if (rc != SD_OK) {
        sd_runner_free(r);
        return rc;
    }
    *out = r;
    return SD_OK;
}

void sd_runner_free(sd_runner *r)
{
    if (!r)
        return;
    for (int i = 0; i < r->jobs; i++)
        sd_sim_free(r->sims[i]);
    free(r->sims);
    pthread_mutex_destroy(&r->lock);
    free(r);
}

int sd_runner_jobs(const sd_runner *r) { return r->jobs; }

int sd_study_columns(const sd_model *m, const int *cols, int ncols, int **out)
{
    int total = sd_model_var_count(m), n = 0;
    *out = malloc((size_t)(total > ncols ? total : ncols) * sizeof **out + 1);
    if (!*out)
        return -1;
    if (cols) {
        memcpy(*out, cols, (size_t)ncols * sizeof *cols);
        return ncols;
    }
    for (int i = 0; i < total; i++)
        if (sd_model_var_is_output(m, i))
            (*out)[n++] = i;
    for (int i = 0; n == 0 && i < total; i++) /* nothing marked: everything */
        (*out)[i] = i;
    return n ? n : total;
}

int sd_runner_reset(const sd_runner *r, sd_sim *s, sd_diags *d)
{
    sd_sim_reset(s);
    return r->prepare ? r->prepare(r->prepare_user, s, d) : SD_OK;
}

sd_sim *sd_runner_sim(sd_runner *r, int i) { return i >= 0 && i < r->jobs ? r->sims[i] : NULL; }

/* The first error of d (else its first message), malloc'd; NULL when d is empty. */
static char *rn_message(const sd_diags *d)
{
    int n = sd_diags_count(d);
    for (int i = 0; i < n; i++)
        if (strstr(sd_diags_message(d, i), ": error: "))
            return strdup(sd_diags_message(d, i));
    return n > 0 ? strdup(sd_diags_message(d, 0)) : NULL;
}

typedef struct {
    sd_runner *r; /* the pool */
    int worker;   /* which simulation */
} rn_worker;

static void *rn_work(void *arg)
{
    rn_worker *w = arg;
    sd_runner *r = w->r;
    sd_sim *s = r->sims[w->worker];
    for (;;) {
        pthread_mutex_lock(&r->lock);
        long i = r->stop ? r->ntodo : r->next++;
        pthread_mutex_unlock(&r->lock);
        if (i >= r->ntodo)
            break;
        long k = r->todo[i];
        char *rec = r->records + (size_t)k * r->size;
        memset(rec, 0, r->size);
        sd_diags *d = sd_diags_new();
        int rc = !d ? SD_ENOMEM : sd_runner_reset(r, s, d);
        if (rc == SD_OK)
            rc = r->fn(r->user, s, k, rec, d);
        r->status[k] = rc;
        r->messages[k] = rc == SD_OK ? NULL : d ? rn_message(d) : strdup("out of memory");
        sd_diags_free(d);
        pthread_mutex_lock(&r->lock);
        r->done++;
        if (r->progress && r->progress(r->progress_user, r->done, r->ntodo))
            r->stop = 1;
        pthread_mutex_unlock(&r->lock);
    }
    return NULL;
}

/* Rank 0 receives the records of the tasks other ranks ran, in task order; each other rank
 * sends its own in the same order (MPI keeps the order of messages between two ranks). */
static int rn_gather(sd_runner *r, long n, int rank, int ranks)
{
    for (long k = 0; k < n; k++) {
        int owner = (int)(k % ranks);
        if (owner == 0 || (rank != 0 && owner != rank))
            continue;
        int head[2]; /* status, length of the message (0: none) */
        char *rec = r->records + (size_t)k * r->size;
        if (rank == 0) {
            if (st_mpi_recv(head, sizeof head, owner) != 0 ||
                st_mpi_recv(rec, r->size, owner) != 0)
                return SD_EMPI;
            r->status[k] = head[0];
            r->messages[k] = NULL;
            if (head[1] > 0) {
                if (!(r->messages[k] = malloc((size_t)head[1] + 1)))
                    return SD_ENOMEM;
                if (st_mpi_recv(r->messages[k], (size_t)head[1], owner) != 0)
                    return SD_EMPI;
                r->messages[k][head[1]] = '\0';
            }
        } else {
            head[0] = r->status[k];
            head[1] = r->messages[k] ? (int)strlen(r->messages[k]) : 0;
            if (st_mpi_send(head, sizeof head, 0) != 0 || st_mpi_send(rec, r->size, 0) != 0 ||
                (head[1] > 0 && st_mpi_send(r->messages[k], (size_t)head[1], 0) != 0))
                return SD_EMPI;
        }
    }
    return SD_OK;
}

int sd_runner_map(sd_runner *r, long n, size_t size, void *records, int *status,
                  char **messages, sd_task_fn fn, void *user, sd_progress_fn progress,
                  void *progress_user)
{
    int rank = sd_mpi_rank(), ranks = sd_mpi_ranks();
    long mine = n > rank ? (n - rank + ranks - 1) / ranks : 0;
    long *todo = malloc((size_t)(mine ? mine : 1) * sizeof *todo);
    if (!todo)
        return SD_ENOMEM;
    for (long i = 0; i < mine; i++)
        todo[i] = rank + i * ranks;
    for (long k = 0; k < n; k++)
        messages[k] = NULL;
    r->todo = todo;
    r->ntodo = mine;
    r->next = r->done = 0;
    r->stop = 0;
    r->size = size;
    r->records = records;
    r->status = status;
    r->messages = messages;
    r->fn = fn;
    r->user = user;
    r->progress = progress;
    r->progress_user = progress_user;

    int nthreads = r->jobs < mine ? r->jobs : (int)(mine > 0 ? mine : 1);
    pthread_t *threads = calloc((size_t)nthreads, sizeof *threads);
    rn_worker *workers = calloc((size_t)nthreads, sizeof *workers);
    int *started = calloc((size_t)nthreads, sizeof *started);
    if (!threads || !workers || !started) {
        free(threads);
        free(workers);
        free(started);
        free(todo);
        return SD_ENOMEM;
    }
    /* worker 0 is this thread; one that cannot start leaves its share to the others */
    for (int i = 0; i < nthreads; i++)
        workers[i] = (rn_worker){r, i};
    for (int i = 1; i < nthreads; i++)
        started[i] = pthread_create(&threads[i], NULL, rn_work, &workers[i]) == 0;
    rn_work(&workers[0]);
    for (int i = 1; i < nthreads; i++)
        if (started[i])
            pthread_join(threads[i], NULL);
    free(threads);
    free(workers);
    free(started);
    free(todo);
    r->todo = NULL;

    int stopped = r->stop;
    if (ranks > 1 && st_mpi_max(stopped, &stopped) != 0)
        return SD_EMPI;
    if (stopped)
        return SD_ESTOPPED;
    return ranks > 1 ? rn_gather(r, n, rank, ranks) : SD_OK;
}
