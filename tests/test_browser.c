/* test_browser.c: a report opened in a real browser. simple report writes a page of two runs
 * (the SIMPLE template and the teacup); headless Chromium (Debian's chromium, which tools/setup
 * installs) loads it from the file with its network features off and a new empty profile,
 * lets the scripts run, and gives back the page as its script left it (--dump-dom) and a
 * screenshot. Checked: the page's status says every chart drew and no error was caught, each
 * chart drew all the rows it was given, the browser logged nothing from the page's console,
 * and the screenshot holds the CG chart's curves in their colours. */
#include "testutil.h"

#include <png.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "clirun.h"
#include "report.h" /* a test of the presentation library: built with it (SIMPLE_REPORT) */

#define RUN(r, ...) CR_DO((r), SIMPLE_BINARY, NULL, __VA_ARGS__)

/* The browser: $SIMPLE_CHROMIUM, else chromium on the PATH. */
static const char *find_chromium(void)
{
    const char *env = getenv("SIMPLE_CHROMIUM");
    if (env && *env)
        return env;
    static char found[1024];
    const char *path = getenv("PATH");
    for (const char *p = path ? path : "/usr/bin"; *p;) {
        size_t n = strcspn(p, ":");
        snprintf(found, sizeof found, "%.*s/chromium", (int)n, p);
        if (access(found, X_OK) == 0)
            return found;
        p += n + (p[n] == ':');
    }
    return NULL;
}

/* Runs the browser on page with the extra arguments (NULL-terminated, at most 4). */
static void browse(cr_run *r, const char *chromium, const char *page, const char *const *extra)
{
    char profile[600], url[1200];
    snprintf(profile, sizeof profile, "--user-data-dir=%s/profile", r->dir);
    snprintf(url, sizeof url, "file://%s", page);
    const char *args[24] = {"--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                            "--no-first-run", "--disable-background-networking",
                            "--disable-component-update", "--disable-sync", profile,
                            "--enable-logging=stderr", "--v=0", "--virtual-time-budget=10000"};
    int n = 12;
    for (int i = 0; extra[i]; i++)
        args[n++] = extra[i];
    args[n++] = url;
    args[n] = NULL;
    cr_do(r, chromium, NULL, args);
    if (r->status != 0) {
        print_error("chromium exited %d:\n%s\n", r->status, r->err);
        fail();
    }
}

/* The value of attribute attr in the element that starts at tag. */
static long attr_long(const char *tag, const char *attr)
{
    const char *end = strchr(tag, '>');
    char key[64];
    snprintf(key, sizeof key, "%s=\"", attr);
    const char *p = strstr(tag, key);
    if (!p || (end && p > end))
        return -1;
    return strtol(p + strlen(key), NULL, 10);
}

static void test_report_in_chromium(void **state)
{
    (void)state;
    const char *chromium = find_chromium();
    if (!chromium) {
        print_error("chromium is not installed: tools/setup installs it (Debian's chromium)\n");
        fail();
    }
    cr_run *r = cr_new("browser");
    assert_non_null(r);
    r->cwd = SIMPLE_SOURCE_DIR;
    r->timeout = 120;
    char cab[600], tea[600], page[600], shot[600];
    snprintf(cab, sizeof cab, "%s/cabinet.csv", r->dir);
    snprintf(tea, sizeof tea, "%s/teacup.csv", r->dir);
    snprintf(page, sizeof page, "%s/report.html", r->dir);
    snprintf(shot, sizeof shot, "%s/shot.png", r->dir);
    RUN(r, "run", "models/simple/simple.xmile", "--stop", "0.3", "--vars",
        "cg acceleration,excursion max,excursion min,point relative displacement[p1,z],"
        "mount deflection[m1,ct],mount force[m1,ct],bottoming count[m1],topping count[m1]",
        "-o", cab);
    cr_expect(r, 0, "");
    RUN(r, "run", "models/examples/teacup.xmile", "-o", tea);
    cr_expect(r, 0, "");
    RUN(r, "report", cab, tea, "-o", page, "--title", "Browser test");
    cr_expect(r, 0, "");

    const char *dom[] = {"--dump-dom", NULL};
    browse(r, chromium, page, dom);
    /* nothing from the page's console: no error, no warning */
    for (const char *line = r->err; line && *line;) {
        const char *nl = strchr(line, '\n');
        if (strstr(line, "CONSOLE") && (!nl || strstr(line, "CONSOLE") < nl)) {
            print_error("the browser's console: %.*s\n", nl ? (int)(nl - line) : (int)strlen(line),
                        line);
            fail();
        }
        line = nl ? nl + 1 : NULL;
    }
    /* charts: the template's CG, relative displacement (p1, z) and mount m1; the teacup's
     * temperature and heat loss (the constants do not move) */
    const char *status = strstr(r->out, "<p id=\"status\"");
    assert_non_null(status);
    assert_int_equal(attr_long(status, "data-errors"), 0);
    assert_int_equal(attr_long(status, "data-drawn"), 5);
    int charts = 0;
    for (const char *c = r->out; (c = strstr(c, "<div class=\"chart\"")); c++) {
        long rows = attr_long(c, "data-rows"), drawn = attr_long(c, "data-drawn");
        if (rows <= 0 || drawn != rows) {
            print_error("chart %d drew %ld of its %ld rows\n", charts, drawn, rows);
            fail();
        }
        charts++;
    }
    assert_int_equal(charts, 5);
    assert_non_null(strstr(r->out, "5 charts drawn."));

    const char *pic[] = {"--screenshot", "--hide-scrollbars", "--window-size=1200,2600", NULL};
    char shot_arg[700];
    snprintf(shot_arg, sizeof shot_arg, "--screenshot=%s", shot);
    pic[0] = shot_arg;
    browse(r, chromium, page, pic);
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    assert_true(png_image_begin_read_from_file(&img, shot));
    img.format = PNG_FORMAT_RGB;
    unsigned char *px = malloc(PNG_IMAGE_SIZE(img));
    assert_non_null(px);
    assert_true(png_image_finish_read(&img, NULL, px, 0, NULL));
    assert_int_equal(img.width, 1200);
    /* the CG chart's y and z curves, in the plots' colours for y and z */
    long orange = 0, green = 0;
    for (long i = 0; i < (long)img.width * img.height; i++) {
        const unsigned char *c = px + 3 * i;
        orange += abs(c[0] - 0xff) < 12 && abs(c[1] - 0x7f) < 12 && abs(c[2] - 0x0e) < 12;
        green += abs(c[0] - 0x2c) < 12 && abs(c[1] - 0xa0) < 12 && abs(c[2] - 0x2c) < 12;
    }
    print_message("screenshot: %ld pixels of y's orange, %ld of z's green\n", orange, green);
    assert_true(orange > 300);
    assert_true(green > 300);
    free(px);
    assert_int_equal(cr_free(r), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_report_in_chromium),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
