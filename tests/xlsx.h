/* xlsx.h: small Excel .xlsx workbooks written for the tests (prefix tx_), so that the reader
 * (engine/sheet.c) and Vensim's GET functions (engine/vget.c) are tested on files whose every
 * cell the test states: a zip (libzip) of the parts an .xlsx has, the cells as given. */
#ifndef SIMPLE_TEST_XLSX_H
#define SIMPLE_TEST_XLSX_H

/* One sheet: its name and the <sheetData> rows as XML ("<row r=\"1\"><c r=\"A1\"><v>1</v>
 * </c></row>"). */
typedef struct {
    const char *name;
    const char *rows;
} tx_sheet;

/* Writes the workbook to path: the sheets, the shared strings (<si> items as XML, may be
 * NULL) and the defined names (<definedName> elements as XML, may be NULL); workbook_xml, when
 * not NULL, replaces the whole of xl/workbook.xml. 0, or -1 when the file could not be made. */
int tx_write(const char *path, const tx_sheet *sheets, int nsheets, const char *strings,
             const char *names, const char *workbook_xml);

#endif
