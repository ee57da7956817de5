/* xlsx.c: writing the small .xlsx workbooks of the tests (see xlsx.h). */
#include "xlsx.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <zip.h>

#define TX_NS "http://schemas.openxmlformats.org/spreadsheetml/2006/main"
#define TX_REL "http://schemas.openxmlformats.org/officeDocument/2006/relationships"

/* Adds a part whose text is malloc'd (taken: libzip frees it). */
static int tx_part(zip_t *z, const char *name, char *text)
{
    if (!text)
        return -1;
    zip_source_t *s = zip_source_buffer(z, text, strlen(text), 1);
    if (!s) {
        free(text);
        return -1;
    }
    if (zip_file_add(z, name, s, ZIP_FL_OVERWRITE) < 0) {
        zip_source_free(s);
        return -1;
    }
    return 0;
}

static char *tx_strf(const char *fmt, const char *a, const char *b)
{
    size_t n = strlen(fmt) + strlen(a) + (b ? strlen(b) : 0) + 1;
    char *s = malloc(n);
    if (s)
        snprintf(s, n, fmt, a, b ? b : "");
    return s;
}

int tx_write(const char *path, const tx_sheet *sheets, int nsheets, const char *strings,
             const char *names, const char *workbook_xml)
{
    int err = 0;
    zip_t *z = zip_open(path, ZIP_CREATE | ZIP_TRUNCATE, &err);
    if (!z)
        return -1;
    int rc = 0;
    char list[4096] = "", rels[4096] = "";
    for (int i = 0; i < nsheets; i++) {
        size_t u = strlen(list), v = strlen(rels);
        snprintf(list + u, sizeof list - u, "<sheet name=\"%s\" sheetId=\"%d\" r:id=\"rId%d\"/>",
                 sheets[i].name, i + 1, i + 1);
        snprintf(rels + v, sizeof rels - v,
                 "<Relationship Id=\"rId%d\" Type=\"" TX_REL "/worksheet\" "
                 "Target=\"worksheets/sheet%d.xml\"/>",
                 i + 1, i + 1);
        char part[64];
        snprintf(part, sizeof part, "xl/worksheets/sheet%d.xml", i + 1);
        rc |= tx_part(z, part,
                      tx_strf("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                              "<worksheet xmlns=\"" TX_NS "\"><sheetData>%s</sheetData>"
                              "</worksheet>",
                              sheets[i].rows, NULL));
    }
    char *wb = workbook_xml ? strdup(workbook_xml) : NULL;
    if (!wb) {
        size_t n = strlen(list) + (names ? strlen(names) : 0) + 512;
        wb = malloc(n);
        if (wb)
            snprintf(wb, n,
                     "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<workbook xmlns=\"" TX_NS
                     "\" xmlns:r=\"" TX_REL "\"><sheets>%s</sheets>%s%s%s</workbook>",
                     list, names ? "<definedNames>" : "", names ? names : "",
                     names ? "</definedNames>" : "");
    }
    rc |= tx_part(z, "xl/workbook.xml", wb);
    rc |= tx_part(z, "xl/_rels/workbook.xml.rels",
                  tx_strf("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<Relationships xmlns=\""
                          "http://schemas.openxmlformats.org/package/2006/relationships\">%s"
                          "</Relationships>",
                          rels, NULL));
    if (strings)
        rc |= tx_part(z, "xl/sharedStrings.xml",
                      tx_strf("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<sst xmlns=\"" TX_NS
                              "\">%s</sst>",
                              strings, NULL));
    if (rc != 0) {
        zip_discard(z);
        return -1;
    }
    return zip_close(z) == 0 ? 0 : -1;
}
