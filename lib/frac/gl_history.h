/* SPDX-License-Identifier: MIT */
/* Private: the GL operator's history as the Newmark stepper drives it - the
 * only operations outside lib/frac/ needs, so that nothing outside it sees
 * the operator's layout (frac_impl.h). */
#ifndef FD_GL_HISTORY_H
#define FD_GL_HISTORY_H

#include "fracdamp/frac.h"

/* The Newmark stepper needs the memory term R = sum_{k=1..len} g_k
 * (x_{len-k} - x_0) of the next sample before that sample is known. Call
 * order per sample: reserve, memory, append; fd_frac_stream_begin starts. */
fd_status fd__gl_reserve(fd_frac *op); /* room for one more sample */
double fd__gl_memory(fd_frac *op);
void fd__gl_append(fd_frac *op, double x);

#endif /* FD_GL_HISTORY_H */
