/* test_install.c: `cmake --install` into a scratch prefix, and what a user then has: simple on
 * its own (its version, the template and its input records found from any folder, the mount
 * library found beside it), the man page made from the --help texts, the headers and libraries
 * a C program builds against through pkg-config, and that program running a model.
 */
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "clirun.h"

/* cr_shell, which must exit 0 (its streams printed when not). */
static void sh_ok(cr_run *r, const char *command)
{
    cr_assert_ran(r, cr_shell(r, command));
    if (r->status != 0)
        fprintf(stderr, "%s\n-> %d\n%s%s", command, r->status, r->out, r->err);
    assert_int_equal(r->status, 0);
}

static void test_install(void **state)
{
    (void)state;
    /* the installed libraries carry the sanitizers' calls, which a plain cc cannot link */
    tu_skip_asan("a program built against the installed libraries is linked without it");
    cr_run *r = cr_new("install");
    assert_non_null(r);
    r->timeout = 300;
    char cmd[4096], prefix[600];
    snprintf(prefix, sizeof prefix, "%s/prefix", r->dir);
    snprintf(cmd, sizeof cmd, "'%s' --install '%s' --prefix '%s' > /dev/null", SIMPLE_CMAKE,
             SIMPLE_BUILD_DIR, prefix);
    sh_ok(r, cmd);

    /* the program, from a folder that holds nothing of SIMPLE's */
    snprintf(cmd, sizeof cmd, "mkdir -p '%s/work' && cd '%s/work' && '%s/bin/simple' --version",
             r->dir, r->dir, prefix);
    sh_ok(r, cmd);
    assert_string_equal(r->out, "simple " SIMPLE_VERSION "\n");
    snprintf(cmd, sizeof cmd,
             "cd '%s/work' && '%s/bin/simple' run models/simple/simple.xmile --stop 0.002 -q "
             "--gf 'input vz=models/inputs/dsf_vz_20ft_14hz.csv' --vars 'cg acceleration' "
             "-o cab.csv",
             r->dir, prefix);
    sh_ok(r, cmd);
    assert_non_null(strstr(r->out, "models/simple/simple.xmile: 3 rows of 3 variables"));
    snprintf(cmd, sizeof cmd, "cd '%s/work' && '%s/bin/simple' mounts show HWR0077-25", r->dir,
             prefix);
    sh_ok(r, cmd);
    assert_non_null(strstr(r->out, "HWR0077-25"));

    /* the man page, from the --help texts */
    char path[800];
    snprintf(path, sizeof path, "%s/share/man/man1/simple.1", prefix);
    char *man = cr_slurp(path);
    assert_non_null(man);
    assert_non_null(strstr(man, ".TH SIMPLE 1 \"\" \"simple " SIMPLE_VERSION "\""));
    assert_non_null(strstr(man, ".SH \"SIMPLE RUN\"\n.nf\nusage: simple run MODEL"));
    assert_non_null(strstr(man, ".SH \"SIMPLE SUMMARY\""));
    free(man);

    /* a program of the user's, built with pkg-config against the installed library */
    const char *src = cr_path(r, "count.c", 0);
    cr_put(src, "#include <stdio.h>\n#include <simple.h>\n"
                "int main(int argc, char **argv)\n{\n"
                "    (void)argc;\n"
                "    sd_diags *d = sd_diags_new();\n"
                "    sd_model *m = NULL;\n"
                "    if (sd_model_load(argv[1], d, &m) != SD_OK)\n"
                "        return 1;\n"
                "    printf(\"%d variables\\n\", sd_model_var_count(m));\n"
                "    sd_model_free(m);\n"
                "    sd_diags_free(d);\n"
                "    return 0;\n}\n");
    snprintf(cmd, sizeof cmd,
             "cd '%s' && PKG_CONFIG_PATH='%s/" SIMPLE_LIBDIR "/pkgconfig' cc -o count count.c "
             "$(PKG_CONFIG_PATH='%s/" SIMPLE_LIBDIR "/pkgconfig' pkg-config --cflags --libs "
             "simple) && ./count '%s/share/simple/models/examples/teacup.xmile'",
             r->dir, prefix, prefix, prefix);
    sh_ok(r, cmd);
    assert_string_equal(r->out, "4 variables\n");
    assert_int_equal(cr_free(r), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_install)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
