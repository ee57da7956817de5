/* main.c: `simple SUBCOMMAND ...`, dispatching to the subcommands in this folder: the table
 * below is the only list of them. */
#include <string.h>

#include "cli.h"

static const struct {
    const char *name;          /* subcommand */
    int (*run)(int, char **);  /* its entry point */
    const char *summary;       /* one line for `simple --help` */
} commands[] = {
    {"run", cmd_run, "simulate a model and write its results"},
    {"check", cmd_check, "parse and compile a model, print every diagnostic"},
    {"info", cmd_info, "variables, evaluation order, stocks; --program for the compiled code"},
    {"modes", cmd_modes, "linearise at the initial state: frequencies, damping, mode shapes"},
    {"convert", cmd_convert, "write a model (Vensim .mdl or XMILE) as XMILE"},
    {"summary", cmd_summary, "the peaks of a results file, and the template's table"},
#ifdef SIMPLE_SHOCK /* the shock toolkit's */
    {"stiffness", cmd_stiffness, "Eq. 11 effective stiffness of a load-deflection curve and the natural frequency"},
    {"transmissibility", cmd_transmissibility, "ratio of the Fourier transforms of an output and an input"},
    {"srs", cmd_srs, "shock response spectrum of an acceleration record"},
    {"input", cmd_input, "generate or import a shock input record (velocity CSV)"},
    {"mounts", cmd_mounts, "the mount library: list, show, apply, import"},
    {"design", cmd_design, "a mount layout judged before any shock run; --optimize improves it"},
#endif
#ifdef SIMPLE_STUDIES /* the studies' */
    {"sensitivity", cmd_sensitivity, "Monte Carlo runs from a Vensim control file (.vsc)"},
    {"batch", cmd_batch, "every case of a CSV file: peaks and the worst case"},
    {"calibrate", cmd_calibrate, "fit constants to measured data (Vensim's .vpd and .voc files)"},
    {"synthesize", cmd_synthesize, "a synthetic measured record: a payoff's variables with noise"},
#endif
#ifdef SIMPLE_REPORT /* the presentation's */
    {"plot", cmd_plot, "plot a results file: PNG, SVG or PDF"},
    {"report", cmd_report, "one self-contained HTML report of run results"},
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
        if (strcmp(argv[1], commands[i].name) == 0)
            return commands[i].run(argc - 1, argv + 1);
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
