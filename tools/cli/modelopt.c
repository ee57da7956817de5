/* modelopt.c: the options that change a model before it is used, shared by every subcommand
 * that takes a MODEL (cli.h's CLI_MODEL_OPTS rows, one table for all): --set, --gf, --data,
 * --mount, --mount-path. The model is loaded with its data files, the parts' curves and the
 * --gf points put in (cli_model_load); the simulation then gets the parts' constants and the
 * --set values (cli_model_settle), --set last so that it wins over a part. */
#include <stdlib.h>

#include "cli.h"

int cli_model_load(const cli_model_args *a, const char *path, const char *who, sd_model **m,
                   cli_mounts **mounts, sd_diags *d)
{
    *mounts = NULL;
    if (!(*m = cli_load_data(path, &a->data, d)))
        return CLI_BAD_INPUT;
    if (a->mounts.n > 0) {
        int rc = cli_mounts_load(&a->mounts, a->mount_path, *m, mounts, d);
        if (rc != SD_OK)
            return rc == SD_ENOMEM ? CLI_RUN_FAILED : CLI_BAD_INPUT;
    }
    for (int i = 0; i < a->gfs.n; i++) {
        char name[512];
        const char *file;
        double *x = NULL, *y = NULL;
        int n = 0;
        if (cli_assignment(a->gfs.v[i], who, "--gf", name, sizeof name, &file, d) != 0 ||
            sd_points_read(file, &x, &y, &n, d) != 0)
            return CLI_BAD_INPUT;
        int rc = sd_model_replace_gf(*m, name, x, y, n, d);
        free(x);
        free(y);
        if (rc != SD_OK)
            return CLI_BAD_INPUT;
    }
    return CLI_OK;
}

int cli_model_settle(const cli_model_args *a, const cli_mounts *mounts, sd_sim *s,
                     const char *who, sd_diags *d)
{
    if (cli_mounts_set(mounts, s, d) != SD_OK || cli_apply_sets(s, &a->sets, who, d) != 0)
        return CLI_BAD_INPUT;
    return CLI_OK;
}

int cli_model_prepare(void *user, sd_sim *s, sd_diags *d)
{
    const cli_model_use *u = user;
    return cli_model_settle(u->args, u->mounts, s, u->who, d) == CLI_OK ? SD_OK : SD_EMODEL;
}

void cli_model_args_free(cli_model_args *a)
{
    free(a->sets.v);
    free(a->gfs.v);
    free(a->data.v);
    free(a->mounts.v);
}
