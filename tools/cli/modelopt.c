/* modelopt.c: the options that change a model before it is used, shared by every subcommand
 * that takes a MODEL (cli.h's CLI_MODEL_OPTS rows, one table for all): --set, --gf, --data,
 * --mount, --mount-path, --input. The model is loaded with its data files, the parts' curves,
 * the --input record and the --gf points put in (cli_model_load); the simulation then gets the parts' constants and the
 * --set values (cli_model_settle), --set last so that it wins over a part. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* The heading of the second column of the CSV at path into buf ("" when its first line is
 * numbers, or it cannot be read): what the points of a --gf say they are. */
static void mo_heading(const char *path, char *buf, size_t size)
{
    buf[0] = '\0';
    FILE *f = fopen(path, "r");
    char line[1024];
    if (!f)
        return;
    while (fgets(line, sizeof line, f) && line[0] == '#')
        ;
    fclose(f);
    const char *p = line + strspn(line, " \t\"");
    if (strchr("0123456789+-.", *p))
        return; /* no header */
    const char *sep = strpbrk(p, ",;\t");
    if (!sep)
        return;
    p = sep + 1 + strspn(sep + 1, " \t\"");
    size_t n = strcspn(p, ",;\t\"\r\n");
    snprintf(buf, size, "%.*s", (int)n, p);
}

int cli_model_load(const cli_model_args *a, const char *path, const char *who, sd_model **m,
                   cli_mounts **mounts, sd_diags *d)
{
    *mounts = NULL;
    if (!(*m = cli_load_data(path, &a->data, &a->limits, d)))
        return CLI_BAD_INPUT;
    if (a->mounts.n > 0) {
        int rc = cli_mounts_load(&a->mounts, a->mount_path, *m, mounts, d);
        if (rc != SD_OK)
            return rc == SD_ENOMEM ? CLI_RUN_FAILED : CLI_BAD_INPUT;
    }
#ifdef SIMPLE_SHOCK
    if (a->input) { /* before --gf, so that a --gf wins over it */
        char shipped[4200];
        int rc = sd_template_input(*m, cli_shipped_path(a->input, shipped, sizeof shipped), d);
        if (rc != SD_OK)
            return rc == SD_ENOMEM ? CLI_RUN_FAILED : CLI_BAD_INPUT;
    }
#endif
    for (int i = 0; i < a->gfs.n; i++) {
        char name[512];
        const char *file;
        double *x = NULL, *y = NULL;
        int n = 0;
        char shipped[4200];
        if (cli_assignment(a->gfs.v[i], who, "--gf", name, sizeof name, &file, d) != 0)
            return CLI_BAD_INPUT;
        file = cli_shipped_path(file, shipped, sizeof shipped);
        if (sd_points_read(file, &x, &y, &n, d) != 0)
            return CLI_BAD_INPUT;
#ifdef SIMPLE_SHOCK
        char heading[256];
        mo_heading(file, heading, sizeof heading);
        sd_template_check_input(name, heading, file, d);
#endif
        int rc = sd_model_replace_gf(*m, name, x, y, n, d);
        free(x);
        free(y);
        if (rc != SD_OK)
            return CLI_BAD_INPUT;
    }
    return CLI_OK;
}

int cli_model_settle(const cli_model_args *a, const cli_mounts *mounts, const sd_model *m,
                     const char *path, sd_sim *s, const char *who, sd_diags *d)
{
    if (cli_mounts_set(mounts, s, d) != SD_OK || cli_apply_sets(s, &a->sets, who, d) != 0)
        return CLI_BAD_INPUT;
#ifdef SIMPLE_SHOCK
    if (sd_template_check(m, s, path, d) != SD_OK)
        return CLI_BAD_INPUT;
#else
    (void)m, (void)path;
#endif
    return CLI_OK;
}

int cli_model_prepare(void *user, sd_sim *s, sd_diags *d)
{
    const cli_model_use *u = user;
    return cli_model_settle(u->args, u->mounts, u->m, u->path, s, u->who, d) == CLI_OK
               ? SD_OK
               : SD_EMODEL;
}

void cli_model_args_free(cli_model_args *a)
{
    free(a->sets.v);
    free(a->gfs.v);
    free(a->data.v);
    free(a->mounts.v);
}
