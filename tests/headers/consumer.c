/* SPDX-License-Identifier: MIT */
/* Built as C99 and C11 with -Wall -Wextra -pedantic -Werror: the public
 * headers must compile for any conforming consumer, not only for us. */
#include <fracdamp/fracdamp.h>

#include <stdio.h>
#include <string.h>

int main(void)
{
    fd_frac *op = NULL;
    if (fd_frac_create_maxwell_grid(&op, 0.5, FD_FRAC_GRID_PAPER, NULL) != FD_OK)
        return 1;
    size_t n = 0;
    fd_status st = fd_frac_states(op, &n);
    fd_frac_free(&op);
    if (st != FD_OK || n != 300 || op != NULL)
        return 1;
    if (strcmp(fd_version_string(), FD_VERSION_STRING) != 0)
        return 1;
    printf("libfracdamp %s: %zu Maxwell states\n", fd_version_string(), n);
    return 0;
}
