/* SPDX-License-Identifier: MIT */
/* The CSV files of fracdamp ensemble; each returns 0, or -1 when a write
 * (or the buffer it needs) failed. */
#ifndef FRACDAMP_CLI_ENSEMBLE_CSV_H
#define FRACDAMP_CLI_ENSEMBLE_CSV_H

#include <stdio.h>

#include <fracdamp/fracdamp.h>

#include "model.h"

/* The oscillator: "t,mean_x,var_x,mean_v,var_v", "x,pdf_x,gauss_x,v,pdf_v,
 * gauss_v", "mean_x,var_x,mean_v,var_v,samples,t_stat,t_end,outside_x,
 * outside_v". */
int cli_write_moments(const fd_ensemble *ens, FILE *fp);
int cli_write_pdf(const fd_ensemble *ens, size_t bins, FILE *fp);
int cli_write_stats(const fd_ensemble *ens, size_t samples, double t_stat, double t_end,
                    FILE *fp);

/* A structure: the columns of each DOF, then of each observed quantity (its
 * v columns empty), in declaration order; pdf and stats rows lead with the
 * name ("dof" column). */
int cli_write_system_moments(const fd_ensemble *ens, const cli_model *desc, FILE *fp);
int cli_write_system_pdf(const fd_ensemble *ens, const cli_model *desc, size_t bins, FILE *fp);
int cli_write_system_stats(const fd_ensemble *ens, const cli_model *desc, size_t samples,
                           double t_stat, double t_end, FILE *fp);

#endif /* FRACDAMP_CLI_ENSEMBLE_CSV_H */
