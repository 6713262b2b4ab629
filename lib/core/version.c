/* SPDX-License-Identifier: MIT */
#include "fracdamp/version.h"

const char *fd_version_string(void) { return FD_VERSION_STRING; }

int fd_version_number(void) { return FD_VERSION_NUMBER; }
