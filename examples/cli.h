/* Shared helpers of the command-line drivers: exit codes, messages, progress bar, JSON strings. */
#ifndef TBLD_CLI_H
#define TBLD_CLI_H

#include <terrabld.h>

/* Exit codes of every driver (DESIGN.md section 9). */
enum { CLI_OK = 0, CLI_FAILED_CHECK = 1, CLI_BAD_INPUT = 2 };

typedef struct {
  const char *prog;
  int quiet;
  tbld_context *ctx;
} cli;

/* Creates the context, with a progress bar on stderr when it is a terminal and not quiet. */
int cli_init(cli *c, const char *prog, int quiet);
void cli_done(cli *c);
/* Prints "prog: <message>" on stderr and returns CLI_BAD_INPUT. */
int cli_fail(const cli *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Prints "prog: " and the context's last error message on stderr; returns CLI_BAD_INPUT. */
int cli_fail_ctx(const cli *c);
/* Informational line on stderr unless quiet. */
void cli_info(const cli *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Parses "X,Y,Z" into v; returns 1 on success. */
int cli_parse_xyz(const char *s, double v[3]);
/* A JSON string literal of s (static buffer is not used: the caller frees the result). */
char *cli_json_string(const char *s);

#endif
