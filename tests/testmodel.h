/* testmodel.h: loading a model in a test (prefix tm_), where the conformance suite is, and
 * catching what a load prints on stderr. tm_load and tm_load_buffer fail the test (cmocka)
 * after printing the diagnostics, so that a test that needs a model says so in one line; a
 * test of a load's status or messages calls sd_model_load itself, or tm_load_fails. */
#ifndef SIMPLE_TESTMODEL_H
#define SIMPLE_TESTMODEL_H

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

#include "simple.h"
#include "testutil.h"

#ifndef SIMPLE_CONFORMANCE_DIR
#define SIMPLE_CONFORMANCE_DIR SIMPLE_SOURCE_DIR "/../shared/conformance"
#endif

/* The model in the file at path; the caller owns it (sd_model_free). */
sd_model *tm_load(const char *path);
/* The model in the len bytes at buf, named name in its diagnostics; the caller owns it. */
sd_model *tm_load_buffer(const char *buf, size_t len, const char *name);
/* Loads text (NUL-terminated, named test.xmile), which must fail with some diagnostic
 * containing message; the diagnostics are printed when none does. */
void tm_load_fails(const char *text, const char *message);

/* The conformance suite's folder: $SIMPLE_CONFORMANCE_DIR when set, else the one the build
 * names. Inline: the build defines SIMPLE_CONFORMANCE_DIR for the test executables, not for
 * this library. */
static inline const char *tm_suite_dir(void)
{
    const char *dir = getenv("SIMPLE_CONFORMANCE_DIR");
    return dir && *dir ? dir : SIMPLE_CONFORMANCE_DIR;
}

/* stderr (fd 2) sent to a temporary file between tm_capture_begin and tm_capture_end: the
 * engine must print nothing itself (libxml2 included), every message being a diagnostic. */
typedef struct {
    FILE *tmp; /* the captured stream */
    int saved; /* the real fd 2 */
} tm_capture;

/* Starts capturing; fails the test when no temporary file can be made. */
void tm_capture_begin(tm_capture *c);
/* Puts stderr back. The number of bytes printed meanwhile; *text, when text is not NULL, gets
 * them (malloc'd, NUL-terminated; NULL when out of memory). */
size_t tm_capture_end(tm_capture *c, char **text);

#endif
