/* io_csv.h - reading back the CSVs regolith writes: one line split in place into cells.
 *
 *   char *p = buffer;                       // NUL-terminated file contents
 *   char *cells[32];
 *   int n = io_csv_split(&p, cells, 32);     // p now at the next line
 *
 * A cell in double quotes may hold commas; "" inside it is one quote. Cells beyond max are
 * dropped (the count returned is at most max). */
#ifndef IO_CSV_H
#define IO_CSV_H

int io_csv_split(char **p, char **cells, int max);

#endif
