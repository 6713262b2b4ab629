// SPDX-License-Identifier: MIT
// Built as C++11 with -Wall -Wextra -pedantic -Werror: the headers must be
// usable from C++ (extern "C", no C-only constructs).
#include <fracdamp/fracdamp.h>

#include <cstdio>
#include <cstring>

int main()
{
    fd_frac *op = nullptr;
    if (fd_frac_create_gl(&op, 0.5, nullptr) != FD_OK)
        return 1;
    fd_frac_backend backend = FD_FRAC_MAXWELL;
    const fd_status st = fd_frac_get_backend(op, &backend);
    fd_frac_free(&op);
    if (st != FD_OK || backend != FD_FRAC_GL || op != nullptr)
        return 1;
    if (std::strcmp(fd_version_string(), FD_VERSION_STRING) != 0)
        return 1;
    std::printf("libfracdamp %s from C++: %s\n", fd_version_string(), fd_status_string(st));
    return 0;
}
