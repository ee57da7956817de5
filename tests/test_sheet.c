/* test_sheet.c: spreadsheets and delimited text as grids of cells (engine/sheet.c). Text: the
 * separators, numbers and texts, quoted cells, empty cells. .xlsx (written here by xlsx.c):
 * shared strings with runs, inline strings, booleans, numbers saved as text, cells without a
 * reference, two sheets, names local to a sheet and global, quoted sheet names; a DOCTYPE in
 * a part refused, a file that is no zip, a part missing. .xls: the suite's BIFF files when the
 * suite is there. Cell references both ways. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "clirun.h"
#include "sheet.h"
#include "testmodel.h"
#include "xlsx.h"

static int setup(void **state)
{
    *state = cr_new("sheet");
    return *state ? 0 : -1;
}

static sh_book *open_ok(const char *path, char sep)
{
    sd_diags *d = sd_diags_new();
    sh_book *b = NULL;
    int rc = sh_open(path, sep, d, &b);
    if (rc != SD_OK)
        sd_diags_print(d, stderr);
    assert_int_equal(rc, SD_OK);
    sd_diags_free(d);
    return b;
}

/* Opening path fails with exactly the one message. */
static void open_fails(const char *path, const char *message)
{
    sd_diags *d = sd_diags_new();
    sh_book *b = NULL;
    assert_int_not_equal(sh_open(path, 0, d, &b), SD_OK);
    assert_null(b);
    if (sd_diags_count(d) != 1 || strcmp(sd_diags_message(d, 0), message) != 0) {
        print_error("expected only: %s\ngot:\n", message);
        sd_diags_print(d, stderr);
    }
    assert_int_equal(sd_diags_count(d), 1);
    assert_string_equal(sd_diags_message(d, 0), message);
    sd_diags_free(d);
}

static double number(const sh_book *b, int sheet, int row, int col)
{
    double x = NAN;
    assert_int_equal(sh_cell(b, sheet, row, col, &x, NULL), SH_NUMBER);
    return x;
}

static const char *text(const sh_book *b, int sheet, int row, int col)
{
    const char *t = NULL;
    assert_int_equal(sh_cell(b, sheet, row, col, NULL, &t), SH_TEXT);
    return t;
}

static void test_cells(void **state)
{
    (void)state;
    int row = -1, col = -1;
    assert_int_equal(sh_parse_cell("B5", &row, &col), 2);
    assert_int_equal(row, 4);
    assert_int_equal(col, 1);
    assert_int_equal(sh_parse_cell("$ab$12", &row, &col), 6);
    assert_int_equal(row, 11);
    assert_int_equal(col, 27);
    assert_int_equal(sh_parse_cell("AZ1:B2", &row, &col), 3); /* the first of a range */
    assert_int_equal(col, 51);
    assert_int_equal(sh_parse_cell("A0", &row, &col), 0);
    assert_int_equal(sh_parse_cell("5B", &row, &col), 0);
    assert_int_equal(sh_parse_cell("time", &row, &col), 0);
    assert_int_equal(sh_parse_cell("AB", &row, &col), 0);
    char name[8];
    sh_col_name(0, name);
    assert_string_equal(name, "A");
    sh_col_name(25, name);
    assert_string_equal(name, "Z");
    sh_col_name(27, name);
    assert_string_equal(name, "AB");
    sh_col_name(701, name);
    assert_string_equal(name, "ZZ");
}

static void test_text(void **state)
{
    cr_run *r = *state;
    const char *path = cr_path(r, "d.csv", 0);
    cr_put(path, "time,1, 2.5 ,\"x, y\"\r\nv,-3e2,,text\n\n7\n");
    sh_book *b = open_ok(path, 0);
    assert_int_equal(sh_sheet_count(b), 1);
    assert_string_equal(sh_sheet_name(b, 0), "d.csv");
    int rows, cols;
    sh_sheet_size(b, 0, &rows, &cols);
    assert_int_equal(rows, 4);
    assert_int_equal(cols, 4);
    assert_string_equal(text(b, 0, 0, 0), "time");
    assert_close(number(b, 0, 0, 1), 1, 0);
    assert_close(number(b, 0, 0, 2), 2.5, 0);
    assert_string_equal(text(b, 0, 0, 3), "x, y");
    assert_close(number(b, 0, 1, 1), -300, 0);
    assert_int_equal(sh_cell(b, 0, 1, 2, NULL, NULL), SH_EMPTY);
    assert_string_equal(text(b, 0, 1, 3), "text");
    assert_int_equal(sh_cell(b, 0, 2, 0, NULL, NULL), SH_EMPTY); /* the blank line */
    assert_close(number(b, 0, 3, 0), 7, 0);
    assert_int_equal(sh_cell(b, 0, 40, 40, NULL, NULL), SH_EMPTY);
    sh_close(b);
    /* a tab file, and a separator of the caller's */
    path = cr_path(r, "d.tab", 0);
    cr_put(path, "a\t1;2\n");
    b = open_ok(path, 0);
    assert_string_equal(text(b, 0, 0, 1), "1;2");
    sh_close(b);
    b = open_ok(path, ';');
    assert_string_equal(text(b, 0, 0, 0), "a\t1");
    assert_close(number(b, 0, 0, 1), 2, 0);
    sh_close(b);
    char message[700];
    snprintf(message, sizeof message, "%s: error: cannot open file: No such file or directory",
             cr_path(r, "none.csv", 0));
    open_fails(cr_path(r, "none.csv", 0), message);
}

static void test_xlsx(void **state)
{
    cr_run *r = *state;
    const char *path = cr_path(r, "book.xlsx", 0);
    const tx_sheet sheets[] = {
        {"Data",
         "<row r=\"1\"><c r=\"A1\" t=\"s\"><v>0</v></c><c r=\"B1\"><v>0.5</v></c>"
         "<c r=\"D1\" t=\"s\"><v>1</v></c></row>"
         "<row r=\"3\"><c t=\"inlineStr\"><is><t>inline</t></is></c><c t=\"b\"><v>1</v></c>"
         "<c r=\"AA3\" t=\"str\"><v>12</v></c><c r=\"AB3\" t=\"e\"><v>#N/A</v></c></row>"},
        {"Two words", "<row r=\"2\"><c r=\"C2\"><v>-1e-3</v></c></row>"},
    };
    assert_int_equal(tx_write(path, sheets, 2,
                              "<si><t>time</t></si><si><r><t>ri</t></r><r><t>ch</t></r></si>",
                              "<definedName name=\"times\">Data!$B$1:$D$1</definedName>"
                              "<definedName name=\"times\" localSheetId=\"1\">'Two words'!C2"
                              "</definedName>"
                              "<definedName name=\"broken\">#REF!</definedName>",
                              NULL),
                     0);
    sh_book *b = open_ok(path, 0);
    assert_int_equal(sh_sheet_count(b), 2);
    assert_string_equal(sh_sheet_name(b, 1), "Two words");
    assert_int_equal(sh_sheet_find(b, "two WORDS"), 1);
    assert_int_equal(sh_sheet_find(b, "Three"), -1);
    assert_string_equal(text(b, 0, 0, 0), "time");
    assert_close(number(b, 0, 0, 1), 0.5, 0);
    assert_string_equal(text(b, 0, 0, 3), "rich");
    assert_string_equal(text(b, 0, 2, 0), "inline"); /* no reference: the row's first cell */
    assert_close(number(b, 0, 2, 1), 1, 0);           /* a boolean, after it */
    assert_string_equal(text(b, 0, 2, 26), "12");     /* a formula's text */
    assert_string_equal(text(b, 0, 2, 27), "#N/A");
    int rows, cols;
    sh_sheet_size(b, 0, &rows, &cols);
    assert_int_equal(rows, 3);
    assert_int_equal(cols, 28);
    assert_close(number(b, 1, 1, 2), -1e-3, 0);
    int sheet, r0, c0, r1, c1;
    assert_int_equal(sh_name_find(b, 0, "TIMES", &sheet, &r0, &c0, &r1, &c1), 0);
    assert_int_equal(sheet, 0);
    assert_int_equal(r0, 0);
    assert_int_equal(c0, 1);
    assert_int_equal(r1, 0);
    assert_int_equal(c1, 3);
    assert_int_equal(sh_name_find(b, 1, "times", &sheet, &r0, &c0, &r1, &c1), 0); /* local */
    assert_int_equal(sheet, 1);
    assert_int_equal(r0, 1);
    assert_int_equal(c0, 2);
    assert_int_equal(r1, 1);
    assert_int_equal(sh_name_find(b, 0, "broken", &sheet, &r0, &c0, &r1, &c1), -1);
    assert_int_equal(sh_name_find(b, 0, "none", &sheet, &r0, &c0, &r1, &c1), -1);
    sh_close(b);
}

static void test_xlsx_refused(void **state)
{
    cr_run *r = *state;
    const char *path = cr_path(r, "bad.xlsx", 0);
    const tx_sheet sheet = {"S", ""};
    /* a DOCTYPE could declare entities that read local files: refused, as in XMILE */
    assert_int_equal(tx_write(path, &sheet, 1, NULL, NULL,
                              "<?xml version=\"1.0\"?>\n<!DOCTYPE w [<!ENTITY e SYSTEM "
                              "\"/etc/passwd\">]>\n<workbook>&e;</workbook>"),
                     0);
    sd_diags *d = sd_diags_new();
    sh_book *b = NULL;
    assert_int_equal(sh_open(path, 0, d, &b), SD_EMODEL);
    assert_null(b);
    int found = 0;
    for (int i = 0; i < sd_diags_count(d); i++)
        found |= strstr(sd_diags_message(d, i), "xl/workbook.xml:2:") != NULL &&
                 strstr(sd_diags_message(d, i), "DOCTYPE declarations are not allowed") != NULL;
    if (!found)
        sd_diags_print(d, stderr);
    assert_true(found);
    sd_diags_free(d);

    path = cr_path(r, "not.xlsx", 0);
    cr_put(path, "a,b\n");
    char message[700];
    snprintf(message, sizeof message,
             "%s: error: not an Excel .xlsx workbook (not a zip archive)", path);
    open_fails(path, message);
}

/* The suite's .xls files (BIFF8, read by FreeXL), when the suite is there. */
static void test_xls(void **state)
{
    (void)state;
    char path[1024];
    snprintf(path, sizeof path, "%s/tests/get_data_args_3d_xls/input.xls", tm_suite_dir());
    FILE *f = fopen(path, "rb");
    if (!f) {
        printf("conformance suite not found: the .xls check skipped\n");
        skip();
    }
    fclose(f);
    sh_book *b = open_ok(path, 0);
    assert_int_equal(sh_sheet_count(b), 1);
    assert_string_equal(sh_sheet_name(b, 0), "Sheet1");
    assert_string_equal(text(b, 0, 3, 1), "time"); /* B4 */
    assert_close(number(b, 0, 3, 8), 30, 0);       /* I4 */
    assert_string_equal(text(b, 0, 4, 1), "Row1"); /* B5 */
    assert_close(number(b, 0, 4, 3), -2, 0);       /* D5 */
    assert_close(number(b, 0, 7, 4), 1, 0);        /* E8 */
    assert_int_equal(sh_cell(b, 0, 0, 0, NULL, NULL), SH_EMPTY);
    sh_close(b);
    char message[1200];
    /* a text file named .xls is not a workbook */
    cr_run *r = *state;
    const char *fake = cr_path(r, "fake.xls", 0);
    cr_put(fake, "not a workbook\n");
    snprintf(message, sizeof message,
             "%s: error: not an Excel .xls workbook (or a damaged one)", fake);
    open_fails(fake, message);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cells),
        cmocka_unit_test_setup_teardown(test_text, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_xlsx, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_xlsx_refused, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_xls, setup, cr_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
