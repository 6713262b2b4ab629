/* SPDX-License-Identifier: MIT */
/* The model file of `--model FILE`: a structure, one declaration per line.
 *
 *     dof NAME mass=M [x0=X] [v0=V]     # declaration order = column order
 *     spring A B k=K [e3=E]             # A, B: DOF names or the word ground
 *     dashpot A B c=C
 *     springpot A B c=C alpha=A
 *     load NAME scale=P                 # f_NAME += P w(t); lines add up
 *     base                              # f_i += -m_i w(t): w is a ground acceleration
 *     observe NAME A B                  # reported quantity x_A - x_B (A a DOF)
 *
 * UTF-8 text; '#' starts a comment; fields are separated by blanks (spaces
 * or tabs); names are [A-Za-z_][A-Za-z0-9_]*, unique among DOFs and observed
 * quantities, `ground` reserved; a DOF may be used before its line; numbers
 * follow number.h. Every error is one line naming --model, the file and the
 * line (exit 2), and nothing is built. */
#ifndef FRACDAMP_CLI_MODEL_H
#define FRACDAMP_CLI_MODEL_H

#include <stddef.h>
#include <stdio.h>

#define CLI_MODEL_NAME_MAX 64
#define CLI_MODEL_MAX_LINES 1000000

typedef enum cli_model_kind {
    CLI_MODEL_SPRING,
    CLI_MODEL_DASHPOT,
    CLI_MODEL_SPRINGPOT,
} cli_model_kind;

typedef struct cli_model_dof {
    char name[CLI_MODEL_NAME_MAX + 1];
    double mass, x0, v0, load; /* load: the sum of its scales, and -m for base */
} cli_model_dof;

typedef struct cli_model_element {
    cli_model_kind kind;
    size_t a, b; /* DOF indices; b may be (size_t)-1, the ground */
    double k, e3, c, alpha;
    size_t line; /* where it was declared */
} cli_model_element;

typedef struct cli_model_observed {
    char name[CLI_MODEL_NAME_MAX + 1];
    size_t a, b;
    size_t line; /* where it was declared */
} cli_model_observed;

typedef struct cli_model {
    size_t dofs, elements, observed;
    cli_model_dof *dof;
    cli_model_element *element;
    cli_model_observed *obs;
} cli_model;

/* Read `fp` (named `path` in messages) into *out. CLI_EXIT_OK, or
 * CLI_EXIT_USAGE after one line naming --model, the file and the line;
 * *out is filled only on success. */
int cli_model_read(const char *cmd, FILE *fp, const char *path, cli_model *out);

/* cli_model_read of the file `path` (not a directory). */
int cli_model_load(const char *cmd, const char *path, cli_model *out);

void cli_model_free(cli_model *m);

#endif /* FRACDAMP_CLI_MODEL_H */
