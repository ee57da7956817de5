/* main.c: `simple SUBCOMMAND ...`, dispatching to the subcommands in this folder: the table
 * below is the only list of them. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

static const struct {
    const char *name;          /* subcommand */
    int (*run)(int, char **);  /* its entry point */
    const char *summary;       /* one line for `simple --help` */
    int one_file;              /* its -o is one file, so that `-o -` is standard output */
} commands[] = {
    {"run", cmd_run, "simulate a model and write its results", 1},
    {"check", cmd_check, "parse and compile a model, print every diagnostic"},
    {"info", cmd_info, "variables, evaluation order, stocks; --program for the compiled code"},
    {"modes", cmd_modes, "linearise at the initial state: frequencies, damping, mode shapes", 1},
    {"convert", cmd_convert, "write a model (Vensim .mdl or XMILE) as XMILE", 1},
    {"summary", cmd_summary, "the peaks of a results file, and the template's table", 0},
#ifdef SIMPLE_SHOCK /* the shock toolkit's */
    {"stiffness", cmd_stiffness, "Eq. 11 effective stiffness of a load-deflection curve and the natural frequency", 1},
    {"transmissibility", cmd_transmissibility, "ratio of the Fourier transforms of an output and an input", 1},
    {"srs", cmd_srs, "shock response spectrum of an acceleration record", 1},
    {"input", cmd_input, "generate or import a shock input record (velocity CSV)", 1},
    {"mounts", cmd_mounts, "the mount library: list, show, apply, import", 1},
    {"design", cmd_design, "a mount layout judged before any shock run; --optimize improves it", 1},
#endif
#ifdef SIMPLE_STUDIES /* the studies' */
    {"sensitivity", cmd_sensitivity, "Monte Carlo runs from a Vensim control file (.vsc)"},
    {"batch", cmd_batch, "every case of a CSV file: peaks and the worst case"},
    {"calibrate", cmd_calibrate, "fit constants to measured data (Vensim's .vpd and .voc files)"},
    {"synthesize", cmd_synthesize, "a synthetic measured record: a payoff's variables with noise", 1},
#endif
#ifdef SIMPLE_REPORT /* the presentation's */
    {"plot", cmd_plot, "plot a results file: PNG, SVG or PDF", 1},
    {"report", cmd_report, "one self-contained HTML report of run results", 1},
#endif
};

static void usage(FILE *out)
{
    fprintf(out, "usage: simple COMMAND [options]\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(out, "  %-17s %s\n", commands[i].name, commands[i].summary);
    fprintf(out, "\n`simple COMMAND --help` describes each command; `simple --version` says which\n"
                 "simple this is.\n");
}

/* `-o -` (or /dev/stdout) of a subcommand whose output is one file: the results go to the
 * process's standard output, and what the subcommand says about them (its summary line) to
 * standard error, so that the two do not mix: -o is given the descriptor the results had,
 * /dev/fd/N in buf, and standard output becomes standard error. 0, or -1 after saying why
 * (a subcommand whose -o is a folder). */
static int route_stdout(int argc, char **argv, int one_file, char *buf, size_t size)
{
    for (int i = 2; i + 1 < argc; i++) {
        if (strcmp(argv[i], "-o") != 0 ||
            (strcmp(argv[i + 1], "-") != 0 && strcmp(argv[i + 1], "/dev/stdout") != 0))
            continue;
        if (!one_file) {
            fprintf(stderr, "simple: error: %s: -o names a folder here; - (standard output) is "
                            "for one file\n", argv[1]);
            return -1;
        }
        fflush(stdout);
        int fd = fcntl(1, F_DUPFD_CLOEXEC, 3);
        if (fd < 0 || dup2(2, 1) < 0) {
            fprintf(stderr, "simple: error: standard output: %s\n", strerror(errno));
            return -1;
        }
        snprintf(buf, size, "/dev/fd/%d", fd);
        argv[i + 1] = buf;
    }
    return 0;
}

/* An output (-o) that is one of the inputs, by any name (a link, ../model.xmile): refused
 * before the subcommand starts, as it would be overwritten (`simple run m.xmile -o
 * m.xmile` replaced the model). The inputs are every other argument that names an existing
 * regular file, also after NAME= (--gf NAME=CSV, --data, --mount). 0, or -1 after saying so. */
static int guard_inputs(int argc, char **argv)
{
    for (int i = 2; i + 1 < argc; i++) {
        struct stat out, in;
        if (strcmp(argv[i], "-o") != 0 || stat(argv[i + 1], &out) != 0 || !S_ISREG(out.st_mode))
            continue;
        for (int j = 2; j < argc; j++) {
            if (j == i + 1)
                continue;
            const char *cand[2] = {argv[j], strchr(argv[j], '=')};
            for (int k = 0; k < 2; k++) {
                const char *p = k && cand[k] ? cand[k] + 1 : cand[k];
                if (p && *p && stat(p, &in) == 0 && in.st_dev == out.st_dev &&
                    in.st_ino == out.st_ino) {
                    fprintf(stderr, "%s: error: the output is the input %s: refused (it would "
                                    "be overwritten)\n", argv[i + 1], p);
                    return -1;
                }
            }
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return CLI_BAD_INPUT;
    }
    if (cli_is_help(argv[1])) {
        usage(stdout);
        return CLI_OK;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("simple %s\n", SIMPLE_VERSION);
        return CLI_OK;
    }
    enum { NCOMMANDS = sizeof commands / sizeof commands[0] };
    const char *names[NCOMMANDS];
    for (size_t i = 0; i < NCOMMANDS; i++) {
        if (strcmp(argv[1], commands[i].name) == 0) {
            char fdname[32]; /* -o's new value when it was -: lives as long as argv */
            if (guard_inputs(argc, argv) != 0 ||
                route_stdout(argc, argv, commands[i].one_file, fdname, sizeof fdname) != 0)
                return CLI_BAD_INPUT;
            return commands[i].run(argc - 1, argv + 1);
        }
        names[i] = commands[i].name;
    }
    const char *near = sd_suggest(argv[1], names, NCOMMANDS);
    if (near)
        fprintf(stderr, "simple: error: unknown command '%s'; did you mean '%s'?\n", argv[1],
                near);
    else
        fprintf(stderr, "simple: error: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return CLI_BAD_INPUT;
}
