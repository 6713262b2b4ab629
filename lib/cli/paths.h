/* SPDX-License-Identifier: MIT */
/* Every file a command touches, resolved before any work: the inputs it
 * reads (a model, a record, a PSD table, partials, a checkpoint to resume)
 * and the outputs it writes (every output option, a partial, a checkpoint).
 * An output that is also an input, or another output, is refused with exit
 * 2 naming both options - so that no run can overwrite what it reads, and
 * no two writers race for one name. Identity is (device, inode) for what
 * exists, (directory's device and inode, name) for a name to be created,
 * after following the symbolic links of the last component, as the writer
 * does (output.h). */
#ifndef FRACDAMP_CLI_PATHS_H
#define FRACDAMP_CLI_PATHS_H

#include <sys/types.h>

typedef struct cli_path {
    const char *option; /* for messages: "out", "model", "a partial", ... */
    const char *shown;  /* the name as given */
    int output;
    int operand; /* an argument, not an option: `option` describes it */
    int exists, regular;
    dev_t dev;
    ino_t ino;
    char *name; /* a new name's last component (its directory is dev, ino) */
} cli_path;

/* As many as the command names: a merge may take thousands of partials. */
typedef struct cli_paths {
    const char *cmd;
    size_t n, cap;
    cli_path *item;
} cli_paths;

void cli_paths_init(cli_paths *set, const char *cmd);
void cli_paths_free(cli_paths *set);

/* A file the command reads (NULL: none). One that does not exist is left
 * for its reader to report. CLI_EXIT_OK, or CLI_EXIT_USAGE after one line. */
int cli_paths_input(cli_paths *set, const char *option, const char *path);

/* An input named by an argument, not an option ("a partial to merge"). */
int cli_paths_operand(cli_paths *set, const char *what, const char *path);

/* A file the command writes (NULL or "-": standard output). CLI_EXIT_OK,
 * or CLI_EXIT_USAGE after one line naming both options of a clash. */
int cli_paths_output(cli_paths *set, const char *option, const char *path);

/* The files a run's options name: --model, --forcing file:, --psd file:. */
struct cli_run;
int cli_paths_run_inputs(cli_paths *set, const struct cli_run *run);

/* A command whose one output is --out: it may not be one of the run's
 * input files. CLI_EXIT_OK, or CLI_EXIT_USAGE after one line. */
int cli_paths_check_run(const char *cmd, const struct cli_run *run);

/* Follow the symbolic links of the last component of `path` to the first
 * name that is not a link (it may not exist). Returns a malloc'd path, or
 * NULL with *err set. */
char *cli_follow_links(const char *path, int *err);

#endif /* FRACDAMP_CLI_PATHS_H */
