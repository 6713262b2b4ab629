/* SPDX-License-Identifier: MIT */
/* fracdamp sample: one response x(t), x'(t) as CSV "t,x,v". */
#include <string.h>

#include "cli.h"

#define CMD "sample"

typedef struct row_sink {
    FILE *fp;
    int failed;
} row_sink;

static int write_row(double t, double x, double v, void *user)
{
    row_sink *sink = user;
    /* %.17g round-trips every double: the file holds the computed values. */
    if (fprintf(sink->fp, "%.17g,%.17g,%.17g\n", t, x, v) < 0) {
        sink->failed = 1;
        return 1;
    }
    return 0;
}

static void sample_help(FILE *to)
{
    fprintf(to, "usage: fracdamp sample [options]\n"
                "Integrate x'' + c D^a x + omega0^2 x + eps x^3 = f(t) from rest and write\n"
                "CSV 't,x,v', one row every K steps from t = 0.\n"
                "Options:\n");
    cli_run_help(to);
    fprintf(to, "Exit status: 0 success, 1 run-time failure, 2 invalid option or value,\n"
                "3 the integration diverged. A failed run leaves no output file.\n");
}

int cli_sample(int argc, char **argv)
{
    if (cli_wants_help(argc, argv, 2)) {
        sample_help(stdout);
        return CLI_EXIT_OK;
    }
    cli_run run;
    cli_option opts[32];
    cli_run_defaults(&run);
    int rc = cli_apply_preset(CMD, argc, argv, 2, &run);
    if (rc != CLI_EXIT_OK)
        return rc;
    const size_t nopts = cli_run_options(&run, opts, 32);
    rc = cli_parse(CMD, argc, argv, 2, opts, nopts);
    if (rc != CLI_EXIT_OK)
        return rc;

    fd_duffing *model = NULL;
    fd_forcing *forcing = NULL;
    rc = cli_build(CMD, &run, &model, &forcing);
    if (rc != CLI_EXIT_OK)
        return rc;
    fd_driver *driver = NULL;
    fd_status st = fd_driver_create(&driver, model, run.dt, NULL);
    if (st == FD_OK)
        st = fd_driver_set_bound(driver, run.bound);
    if (st == FD_OK && run.newton > 0)
        st = fd_driver_set_newton(driver, (unsigned)run.newton, 1e-12);
    if (st != FD_OK) {
        fprintf(stderr, "fracdamp " CMD ": %s\n", fd_status_string(st));
        rc = CLI_EXIT_USAGE;
        goto done;
    }

    cli_output out;
    rc = cli_output_open(&out, CMD, "out", run.out);
    if (rc != CLI_EXIT_OK)
        goto done;
    row_sink sink = {out.fp, 0};
    fputs("t,x,v\n", out.fp);
    fd_driver_set_output(driver, run.every, write_row, &sink);
    st = fd_driver_run(driver, forcing, run.t_end);
    if (st == FD_OK) {
        rc = cli_output_commit(&out, CMD);
    } else {
        cli_output_discard(&out);
        double t = 0.0;
        fd_driver_state(driver, &t, NULL, NULL);
        if (st == FD_EDIVERGED) {
            fprintf(stderr,
                    "fracdamp " CMD ": the integration diverged at t = %g (|x| or |v| above "
                    "--bound %g, or not finite)\n",
                    t, run.bound);
            rc = CLI_EXIT_DIVERGED;
        } else {
            fprintf(stderr, "fracdamp " CMD ": %s at t = %g\n",
                    sink.failed ? "writing the output failed" : fd_status_string(st), t);
            rc = CLI_EXIT_RUNTIME;
        }
    }
done:
    fd_driver_free(&driver);
    fd_forcing_free(&forcing);
    fd_duffing_free(&model);
    return rc;
}
