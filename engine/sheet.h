/* sheet.h: spreadsheets and delimited text files as grids of cells (prefix sh_), for the
 * functions of a model that read data files (Vensim's GET XLS and GET DIRECT, vget.c).
 *
 * A book is an Excel workbook (.xls, the BIFF format, read by FreeXL; .xlsx and .xlsm, a zip of
 * XML parts, read by libzip and libxml2 under the XMILE reader's policy) or one delimited text
 * file (a book of one sheet). A cell holds a number, a text or nothing; rows and columns count
 * from 0. Formulas are not evaluated: a workbook's cells hold the values its program saved.
 * A book is read whole when opened and does not change; it knows nothing of models.
 */
#ifndef SIMPLE_SHEET_H
#define SIMPLE_SHEET_H

#include "simple.h"

typedef struct sh_book sh_book;

typedef enum {
    SH_EMPTY = 0, /* nothing in the cell (or no such cell) */
    SH_NUMBER,    /* a number (booleans are 0 and 1) */
    SH_TEXT,      /* a text, also a number saved as text and an error value (#N/A) */
} sh_kind;

/* Opens the book at path: the kind from the extension (.xls; .xlsx, .xlsm; anything else is
 * text, cells separated by sep, or by a comma for .csv and a tab otherwise when sep is 0). The
 * whole file is read now. SD_OK with *out (the caller's, sh_close); else SD_EIO (cannot be
 * read), SD_EMODEL (not such a file; reasons in d, naming path) or SD_ENOMEM. */
int sh_open(const char *path, char sep, sd_diags *d, sh_book **out);
void sh_close(sh_book *b);

/* The sheets: how many, the name of each, the sheet named name (any case) or -1. A text file
 * has one sheet, named after the file. */
int sh_sheet_count(const sh_book *b);
const char *sh_sheet_name(const sh_book *b, int sheet);
int sh_sheet_find(const sh_book *b, const char *name);
/* The rows and columns up to the last cell that holds something. */
void sh_sheet_size(const sh_book *b, int sheet, int *rows, int *cols);

/* Cell (row, col) of a sheet: its kind, with the number in *x or the text in *text (the book's;
 * NULL pointers are not written). */
sh_kind sh_cell(const sh_book *b, int sheet, int row, int col, double *x, const char **text);

/* A defined name (a named range) of the book, as a sheet and a rectangle of cells: one local to
 * sheet `scope` first, then a global one. 0, or -1 when there is none (or it names something
 * other than one rectangle of one sheet). */
int sh_name_find(const sh_book *b, int scope, const char *name, int *sheet, int *row0, int *col0,
                 int *row1, int *col1);

/* "A1" style cell references: the cell at *s ("B5", "$AB$12", any case), 0-based, and how many
 * characters it took (0 when there is none: no letters, no digits, or out of range). */
int sh_parse_cell(const char *s, int *row, int *col);
/* Column col as letters ("A", "AB") in buf of at least 4 bytes. */
void sh_col_name(int col, char *buf);

#endif
