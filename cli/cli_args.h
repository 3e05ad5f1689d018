/* The command line's values, parsed without printing (the fuzz target
 * tests/fuzz/fuzz_args.c calls these directly): number lists with units,
 * --over lists, counts and COMP.NAME paths. Errors are DM_EUSAGE with a
 * message that names the option, e.g.
 *   --velocities: '50' has no unit: a bare number is m/s, and 50 m/s is more
 *   than the 10 m/s that is plausible; give a unit, e.g. '50,100 mm/s' */
#ifndef CLI_ARGS_H
#define CLI_ARGS_H

#include <stddef.h>
#include <stdio.h>

#include "dm_error.h"

/* Bounds of a list on the command line (values, not characters: the text
 * may be as long as the shell allows). */
#define CLI_MAX_LIST 10000
/* Runs of one sweep or bench (list values times --over values). */
#define CLI_MAX_RUNS 100000
/* An --over value as written (it is kept, shown and written as text). */
#define CLI_MAX_OVER_VALUE 63
/* COMP.NAME: two names of at most 128 characters (DM_MODEL_MAX_NAME). */
#define CLI_MAX_PATH 257

/* A list of numbers "V1,V2,..." converted to the SI unit `unit`. Each
 * value may carry its own unit ("50mm/s,0.1 m/s"); a value without one
 * takes the unit of the last value ("50,100 mm/s"); when the last has none
 * either, the values are bare numbers in `unit`, refused when their
 * magnitude is above bare_max (0: no bound; < 0: every bare number, for a
 * quantity no unit is natural for) with a hint to give a unit
 * (`example` is the hint's list, e.g. "50,100 mm/s"). Values are decimal
 * numbers with an optional exponent; NaN, infinity and values that
 * overflow are refused, as are empty values and more than CLI_MAX_LIST
 * values. *out (free it) holds *n >= 1 values on success. */
int cli_numbers_parse(const char *opt, const char *text, const char *unit,
                      double bare_max, const char *example, double **out,
                      size_t *n, dm_error *err);

/* The unit a list or quantity was written in, to display it back: the
 * word after its last number ("50,100 mm/s" -> "mm/s") if it is a unit of
 * si_unit's dimension, else dflt (a bare list, or none given). *scale is
 * the SI value of one display unit (mm/s: 1e-3). */
void cli_display_unit(const char *text, const char *si_unit, const char *dflt,
                      char *unit, size_t size, double *scale);

/* One quantity ("25 mm"), by the rules of cli_numbers_parse (a bare
 * number in `unit` up to bare_max); a list is refused. */
int cli_quantity_parse(const char *opt, const char *text, const char *unit,
                       double bare_max, const char *example, double *out,
                       dm_error *err);

/* --over COMP.PARAM=V1,V2,...: *key is the COMP.PARAM part and vals[0..n-1]
 * the values as written (trimmed), all inside one allocation: free(*key)
 * and free(*vals). At most CLI_MAX_LIST values of at most
 * CLI_MAX_OVER_VALUE characters each; no empty value; a key of at most
 * CLI_MAX_PATH characters. */
int cli_over_parse(const char *opt, const char *text, char **key, char ***vals,
                   size_t *n, dm_error *err);

/* A whole number in [min, max], e.g. -j or --cycles: "3" but not "3x",
 * "1e3", "" or a value out of range. */
int cli_count_parse(const char *opt, const char *text, long min, long max,
                    long *out, dm_error *err);

/* Simulations in parallel (-j): at most this many threads. */
#define CLI_MAX_JOBS 1024

/* The jobs option at argv[*i]: "-j N", "-jN" or "--jobs N", a whole
 * number in [1, CLI_MAX_JOBS]. Returns 0 when argv[*i] is not it; 1 with
 * *jobs set and *i on the option's last word; -1 with err set (value
 * missing or refused, named as the option was written: "-j" or
 * "--jobs"). */
int cli_jobs_parse(int argc, char *const *argv, int *i, long *jobs,
                   dm_error *err);

/* COMP.NAME for options like --drive and --force (COMP may be a path
 * into a composite, a.b.NAME): a '.', neither first nor last, at most
 * CLI_MAX_PATH characters. */
int cli_path_parse(const char *opt, const char *text, dm_error *err);

/* "LABEL: 50, 100 mm/s\n": the values of a list as the command read them
 * (each times scale), for its summary. */
void cli_values_print(FILE *f, const char *label, const double *v, size_t n,
                      double scale, const char *unit);

#endif
