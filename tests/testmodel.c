/* testmodel.c: loading a model in a test, and catching stderr (see testmodel.h). */
#include "testmodel.h"

#include <string.h>
#include <unistd.h>

/* The diagnostics are freed before the assert, which does not return. */
static sd_model *tm_loaded(int rc, sd_model *m, sd_diags *d)
{
    if (rc != SD_OK)
        sd_diags_print(d, stderr);
    sd_diags_free(d);
    assert_int_equal(rc, SD_OK);
    assert_non_null(m);
    return m;
}

sd_model *tm_load(const char *path)
{
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    int rc = sd_model_load(path, d, &m);
    return tm_loaded(rc, m, d);
}

sd_model *tm_load_buffer(const char *buf, size_t len, const char *name)
{
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    int rc = sd_model_load_buffer(buf, len, name, d, &m);
    return tm_loaded(rc, m, d);
}

void tm_load_fails(const char *text, const char *message)
{
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    int rc = sd_model_load_buffer(text, strlen(text), "test.xmile", d, &m);
    assert_int_not_equal(rc, SD_OK);
    int found = 0;
    for (int i = 0; i < sd_diags_count(d); i++)
        found |= strstr(sd_diags_message(d, i), message) != NULL;
    if (!found) {
        print_error("no diagnostic contains \"%s\"; got:\n", message);
        sd_diags_print(d, stderr);
    }
    assert_true(found);
    sd_model_free(m);
    sd_diags_free(d);
}

void tm_capture_begin(tm_capture *c)
{
    fflush(stderr);
    c->tmp = tmpfile();
    assert_non_null(c->tmp);
    c->saved = dup(2);
    dup2(fileno(c->tmp), 2);
}

size_t tm_capture_end(tm_capture *c, char **text)
{
    fflush(stderr);
    dup2(c->saved, 2);
    close(c->saved);
    fseek(c->tmp, 0, SEEK_END);
    long n = ftell(c->tmp);
    size_t len = n > 0 ? (size_t)n : 0;
    if (text) {
        char *s = malloc(len + 1);
        rewind(c->tmp);
        size_t got = s && len ? fread(s, 1, len, c->tmp) : 0;
        if (s)
            s[got] = '\0';
        *text = s;
    }
    fclose(c->tmp);
    return len;
}
