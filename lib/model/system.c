/* SPDX-License-Identifier: MIT */
/* The structural model of system.h: DOFs, elements, load vector, observed
 * quantities, and its exact linear frequency response. */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "../core/constants.h"
#include "duffing_impl.h"
#include "system_impl.h"
#include "../core/error.h"

fd_status fd_system_create(fd_system **out, size_t dofs, const fd_allocator *alloc)
{
    if (!out)
        return FD_FAIL_NULLS(out);
    if (dofs == 0 || dofs > FD_SYSTEM_MAX_DOFS)
        return FD_FAIL(FD_ESIZE, "dofs = %zu outside [1, %d]", dofs, FD_SYSTEM_MAX_DOFS);
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_system *s = fns.malloc_fn(sizeof *s, fns.user);
    if (!s)
        return FD_FAIL_NOMEM();
    double *block = fd__alloc_array(&fns, dofs, 4 * sizeof(double));
    if (!block) {
        fns.free_fn(s, fns.user);
        return FD_FAIL_NOMEM();
    }
    *s = (fd_system){
        .alloc = fns,
        .n = dofs,
        .mass = block,
        .x0 = block + dofs,
        .v0 = block + 2 * dofs,
        .load = block + 3 * dofs,
    };
    for (size_t i = 0; i < dofs; ++i) {
        s->mass[i] = 1.0;
        s->x0[i] = s->v0[i] = s->load[i] = 0.0;
    }
    *out = s;
    return FD_OK;
}

void fd_system_free(fd_system **system)
{
    if (!system || !*system)
        return;
    fd_system *s = *system;
    const fd_alloc_fns fns = s->alloc;
    for (size_t e = 0; e < s->elements; ++e)
        fd_frac_free(&s->element[e].op);
    fd__free(&fns, s->element);
    fd__free(&fns, s->observed);
    fd__free(&fns, s->mass);
    fns.free_fn(s, fns.user);
    *system = NULL;
}

/* FD_ESIZE unless `dof` is one of the system's DOFs. */
static fd_status check_dof(const fd_system *s, size_t dof, const char *fn)
{
    if (dof >= s->n)
        return fd__fail(FD_ESIZE, fn, "dof = %zu must be < %zu (the DOF count)", dof, s->n);
    return FD_OK;
}

fd_status fd_system_set_mass(fd_system *system, size_t dof, double mass)
{
    if (!system)
        return FD_FAIL_NULLS(system);
    fd_system *s = system;
    if (check_dof(s, dof, __func__) != FD_OK)
        return FD_ESIZE;
    if (!isfinite(mass))
        return FD_FAIL(FD_ENOTFINITE, "mass is NaN or infinite (%g)", mass);
    if (!(mass > 0.0))
        return FD_FAIL(FD_EDOMAIN, "mass = %g must be > 0", mass);
    s->mass[dof] = mass;
    return FD_OK;
}

fd_status fd_system_set_initial(fd_system *system, size_t dof, double x0, double v0)
{
    if (!system)
        return FD_FAIL_NULLS(system);
    fd_system *s = system;
    if (check_dof(s, dof, __func__) != FD_OK)
        return FD_ESIZE;
    if (!isfinite(x0))
        return FD_FAIL(FD_ENOTFINITE, "x0 is NaN or infinite (%g)", x0);
    if (!isfinite(v0))
        return FD_FAIL(FD_ENOTFINITE, "v0 is NaN or infinite (%g)", v0);
    s->x0[dof] = x0;
    s->v0[dof] = v0;
    return FD_OK;
}

/* The two ends of an element or observed quantity: distinct, b may be ground. */
static fd_status check_ends(const fd_system *s, size_t a, size_t b, const char *fn)
{
    if (a == FD_GROUND)
        return fd__fail(FD_ESIZE, fn, "a = FD_GROUND: a must be a DOF (< %zu)", s->n);
    if (a >= s->n)
        return fd__fail(FD_ESIZE, fn, "a = %zu must be < %zu (the DOF count)", a, s->n);
    if (b != FD_GROUND && b >= s->n)
        return fd__fail(FD_ESIZE, fn, "b = %zu must be < %zu (the DOF count) or FD_GROUND", b,
                        s->n);
    if (a == b)
        return fd__fail(FD_ESIZE, fn, "a = b = %zu: the two ends must differ", a);
    return FD_OK;
}

/* Append `el` (its operator already owned by the caller's copy). */
static fd_status add_element(fd_system *s, const fd_element *el, const char *fn)
{
    if (s->elements == s->element_cap) {
        const size_t cap = s->element_cap ? 2 * s->element_cap : 8;
        fd_element *grown = fd__realloc_array(&s->alloc, s->element, cap, sizeof *grown);
        if (!grown)
            return fd__fail(FD_ENOMEM, fn, "out of memory");
        s->element = grown;
        s->element_cap = cap;
    }
    s->element[s->elements++] = *el;
    return FD_OK;
}

fd_status fd_system_add_spring(fd_system *system, size_t a, size_t b, double k, double e3)
{
    if (!system)
        return FD_FAIL_NULLS(system);
    fd_system *s = system;
    fd_status st = check_ends(s, a, b, __func__);
    if (st != FD_OK)
        return st;
    if (!isfinite(k))
        return FD_FAIL(FD_ENOTFINITE, "k is NaN or infinite (%g)", k);
    if (!isfinite(e3))
        return FD_FAIL(FD_ENOTFINITE, "e3 is NaN or infinite (%g)", e3);
    if (k < 0.0)
        return FD_FAIL(FD_EDOMAIN, "k = %g must be >= 0", k);
    const fd_element el = {.kind = FD_ELEMENT_SPRING, .a = a, .b = b, .k = k, .e3 = e3};
    return add_element(s, &el, __func__);
}

fd_status fd_system_add_dashpot(fd_system *system, size_t a, size_t b, double c)
{
    if (!system)
        return FD_FAIL_NULLS(system);
    fd_system *s = system;
    fd_status st = check_ends(s, a, b, __func__);
    if (st != FD_OK)
        return st;
    if (!isfinite(c))
        return FD_FAIL(FD_ENOTFINITE, "c is NaN or infinite (%g)", c);
    if (c < 0.0)
        return FD_FAIL(FD_EDOMAIN, "c = %g must be >= 0", c);
    const fd_element el = {.kind = FD_ELEMENT_DASHPOT, .a = a, .b = b, .c = c};
    return add_element(s, &el, __func__);
}

fd_status fd_system_add_springpot(fd_system *system, size_t a, size_t b, double c,
                                  const fd_frac *op)
{
    if (!system || !op)
        return FD_FAIL_NULLS(system, op);
    fd_system *s = system;
    fd_status st = check_ends(s, a, b, __func__);
    if (st != FD_OK)
        return st;
    if (!isfinite(c))
        return FD_FAIL(FD_ENOTFINITE, "c is NaN or infinite (%g)", c);
    if (c < 0.0)
        return FD_FAIL(FD_EDOMAIN, "c = %g must be >= 0", c);
    fd_element el = {.kind = FD_ELEMENT_SPRINGPOT, .a = a, .b = b, .c = c};
    st = fd__fail_as(fd_frac_clone(op, &el.op), __func__);
    if (st == FD_OK)
        st = add_element(s, &el, __func__);
    if (st != FD_OK)
        fd_frac_free(&el.op);
    return st;
}

fd_status fd_system_add_element(fd_system *system, size_t a, size_t b, fd_element_fn fn,
                                void *user)
{
    if (!system || !fn)
        return FD_FAIL_NULLS(system, fn);
    fd_system *s = system;
    fd_status st = check_ends(s, a, b, __func__);
    if (st != FD_OK)
        return st;
    const fd_element el = {.kind = FD_ELEMENT_USER, .a = a, .b = b, .fn = fn, .user = user};
    return add_element(s, &el, __func__);
}

fd_status fd_system_add_load(fd_system *system, size_t dof, double p)
{
    if (!system)
        return FD_FAIL_NULLS(system);
    fd_system *s = system;
    if (check_dof(s, dof, __func__) != FD_OK)
        return FD_ESIZE;
    if (!isfinite(p))
        return FD_FAIL(FD_ENOTFINITE, "p is NaN or infinite (%g)", p);
    if (!isfinite(s->load[dof] + p))
        return FD_FAIL(FD_ENOTFINITE, "p = %g makes the load on DOF %zu infinite (%g + p)", p,
                       dof, s->load[dof]);
    s->load[dof] += p;
    return FD_OK;
}

fd_status fd_system_add_base(fd_system *system)
{
    if (!system)
        return FD_FAIL_NULLS(system);
    fd_system *s = system;
    for (size_t i = 0; i < s->n; ++i)
        if (!isfinite(s->load[i] - s->mass[i]))
            return FD_FAIL(FD_ENOTFINITE, "the load on DOF %zu less its mass is infinite (%g - %g)",
                           i, s->load[i], s->mass[i]);
    for (size_t i = 0; i < s->n; ++i)
        s->load[i] -= s->mass[i];
    return FD_OK;
}

fd_status fd_system_add_observed(fd_system *system, size_t a, size_t b)
{
    if (!system)
        return FD_FAIL_NULLS(system);
    fd_system *s = system;
    fd_status st = check_ends(s, a, b, __func__);
    if (st != FD_OK)
        return st;
    if (s->observed_count == s->observed_cap) {
        const size_t cap = s->observed_cap ? 2 * s->observed_cap : 8;
        size_t *grown = fd__realloc_array(&s->alloc, s->observed, cap, 2 * sizeof *grown);
        if (!grown)
            return FD_FAIL_NOMEM();
        s->observed = grown;
        s->observed_cap = cap;
    }
    s->observed[2 * s->observed_count] = a;
    s->observed[2 * s->observed_count + 1] = b;
    ++s->observed_count;
    return FD_OK;
}

fd_status fd_system_dofs(const fd_system *system, size_t *dofs)
{
    if (!system || !dofs)
        return FD_FAIL_NULLS(system, dofs);
    *dofs = system->n;
    return FD_OK;
}

fd_status fd_system_observed(const fd_system *system, size_t *count)
{
    if (!system || !count)
        return FD_FAIL_NULLS(system, count);
    *count = system->observed_count;
    return FD_OK;
}

fd_status fd_system_elements(const fd_system *system, size_t *count)
{
    if (!system || !count)
        return FD_FAIL_NULLS(system, count);
    *count = system->elements;
    return FD_OK;
}

fd_status fd_system_state_size(const fd_system *system, size_t *dim)
{
    if (!system || !dim)
        return FD_FAIL_NULLS(system, dim);
    const fd_system *s = system;
    size_t total = 2 * s->n;
    for (size_t e = 0; e < s->elements; ++e) {
        if (s->element[e].kind == FD_ELEMENT_SPRINGPOT)
            total += fd__springpot_states(s->element[e].op); /* GL: 0 */
    }
    *dim = total;
    return FD_OK;
}

fd_status fd_system_initial_state(const fd_system *system, size_t dim, double *z)
{
    if (!system || !z)
        return FD_FAIL_NULLS(system, z);
    const fd_system *s = system;
    size_t expect = 0;
    fd_system_state_size(s, &expect);
    if (dim != expect)
        return FD_FAIL(FD_ESIZE, "dim = %zu must be %zu (fd_system_state_size)", dim, expect);
    for (size_t i = 0; i < s->n; ++i) {
        z[i] = s->x0[i];
        z[s->n + i] = s->v0[i];
    }
    for (size_t j = 2 * s->n; j < dim; ++j)
        z[j] = 0.0;
    return FD_OK;
}

fd_status fd_system_backend(const fd_system *system, fd_frac_backend *backend)
{
    if (!system || !backend)
        return FD_FAIL_NULLS(system, backend);
    const fd_system *s = system;
    int maxwell = 0, gl = 0;
    for (size_t e = 0; e < s->elements; ++e) {
        if (s->element[e].kind != FD_ELEMENT_SPRINGPOT)
            continue;
        fd_frac_backend b = FD_FRAC_MAXWELL;
        fd_frac_get_backend(s->element[e].op, &b);
        maxwell |= b == FD_FRAC_MAXWELL;
        gl |= b == FD_FRAC_GL;
    }
    if (maxwell && gl)
        return FD_FAIL(FD_EBACKEND, "springpots on both Maxwell banks and GL: one kind only");
    *backend = gl ? FD_FRAC_GL : FD_FRAC_MAXWELL;
    return FD_OK;
}

/* ---- Frequency response ---- */

/* A springpot's (i w)^a: the true one, or its bank's approximation. */
static double complex springpot_response(const fd_element *el, double omega, int exact)
{
    fd_frac_backend backend = FD_FRAC_GL;
    fd_frac_get_backend(el->op, &backend);
    if (!exact && backend == FD_FRAC_MAXWELL) {
        double re = 0.0, im = 0.0;
        fd_frac_maxwell_response(el->op, omega, &re, &im);
        return re + I * im;
    }
    double a = 0.0;
    fd_frac_alpha(el->op, &a);
    if (omega == 0.0)
        return 0.0;
    const double mag = pow(omega, a);
    return mag * cos(0.5 * a * FD_PI) + I * (mag * sin(0.5 * a * FD_PI));
}

/* Add stiffness `k` between a and b to the n x n matrix Z (row-major). */
static void stamp(double complex *Z, size_t n, size_t a, size_t b, double complex k)
{
    Z[a * n + a] += k;
    if (b == FD_GROUND)
        return;
    Z[b * n + b] += k;
    Z[a * n + b] -= k;
    Z[b * n + a] -= k;
}

/* Solve Z X = rhs in place (Gaussian elimination, partial pivoting); 0 if
 * Z is singular. */
static int solve_complex(double complex *Z, double complex *x, size_t n)
{
    for (size_t k = 0; k < n; ++k) {
        size_t piv = k;
        for (size_t i = k + 1; i < n; ++i)
            if (cabs(Z[i * n + k]) > cabs(Z[piv * n + k]))
                piv = i;
        if (!(cabs(Z[piv * n + k]) > 0.0))
            return 0;
        if (piv != k) {
            for (size_t j = 0; j < n; ++j) {
                const double complex t = Z[k * n + j];
                Z[k * n + j] = Z[piv * n + j];
                Z[piv * n + j] = t;
            }
            const double complex t = x[k];
            x[k] = x[piv];
            x[piv] = t;
        }
        for (size_t i = k + 1; i < n; ++i) {
            const double complex f = Z[i * n + k] / Z[k * n + k];
            if (f == 0.0)
                continue;
            for (size_t j = k; j < n; ++j)
                Z[i * n + j] -= f * Z[k * n + j];
            x[i] -= f * x[k];
        }
    }
    for (size_t k = n; k-- > 0;) {
        double complex acc = x[k];
        for (size_t j = k + 1; j < n; ++j)
            acc -= Z[k * n + j] * x[j];
        x[k] = acc / Z[k * n + k];
    }
    return 1;
}

int fd__system_solve(const fd_system *s, double omega, int exact, const double *elem_k,
                     const double *elem_c, double complex *Z, double complex *x)
{
    const size_t n = s->n;
    for (size_t i = 0; i < n * n; ++i)
        Z[i] = 0.0;
    for (size_t i = 0; i < n; ++i) {
        Z[i * n + i] = -omega * omega * s->mass[i];
        x[i] = s->load[i];
    }
    for (size_t e = 0; e < s->elements; ++e) {
        const fd_element *el = &s->element[e];
        double complex k = 0.0;
        if (el->kind == FD_ELEMENT_SPRING)
            k = elem_k ? elem_k[e] : el->k;
        else if (el->kind == FD_ELEMENT_DASHPOT)
            k = I * (omega * el->c);
        else if (el->kind == FD_ELEMENT_USER)
            k = elem_k[e] + I * (omega * elem_c[e]);
        else
            k = el->c * springpot_response(el, omega, exact);
        stamp(Z, n, el->a, el->b, k);
    }
    if (!solve_complex(Z, x, n))
        return 0;
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(creal(x[i])) || !isfinite(cimag(x[i])))
            return 0;
    return 1;
}

fd_status fd_system_response(const fd_system *system, double omega, int exact, size_t dofs,
                             double *re, double *im)
{
    if (!system || !re || !im)
        return FD_FAIL_NULLS(system, re, im);
    const fd_system *s = system;
    if (!isfinite(omega))
        return FD_FAIL(FD_ENOTFINITE, "omega is NaN or infinite (%g)", omega);
    if (omega < 0.0)
        return FD_FAIL(FD_EDOMAIN, "omega = %g must be >= 0", omega);
    if (dofs != s->n)
        return FD_FAIL(FD_ESIZE, "dofs = %zu must be %zu (the DOF count)", dofs, s->n);
    for (size_t e = 0; e < s->elements; ++e)
        if (s->element[e].kind == FD_ELEMENT_USER)
            return FD_FAIL(FD_EBACKEND, "element %zu is a user element: not linear", e);
    const size_t n = s->n;
    if (n > SIZE_MAX / n)
        return FD_FAIL_NOMEM();
    double complex *Z = fd__alloc_array(&s->alloc, n * n + n, sizeof *Z);
    if (!Z)
        return FD_FAIL_NOMEM();
    double complex *x = Z + n * n;
    const int ok = fd__system_solve(s, omega, exact, NULL, NULL, Z, x);
    if (ok)
        for (size_t i = 0; i < n; ++i) {
            re[i] = creal(x[i]);
            im[i] = cimag(x[i]);
        }
    fd__free(&s->alloc, Z);
    if (!ok)
        return FD_FAIL(FD_EDOMAIN, "Z(omega) is singular at omega = %g (or X is not finite)",
                       omega);
    return FD_OK;
}

/* ---- Duffing as a one-DOF system ---- */

/* Its only failure is FD_ENOMEM, its message naming the public function
 * that ran out (fd_system_create, fd_system_add_springpot, ...): callers
 * relabel it, fd__fail_as(st, __func__). */
fd_status fd__system_from_duffing(const fd_duffing *model, const fd_alloc_fns *fns,
                                  fd_system **out)
{
    const fd_allocator hook = {*fns};
    fd_system *s = NULL;
    fd_status st = fd_system_create(&s, 1, &hook);
    if (st != FD_OK)
        return st;
    s->x0[0] = model->x0;
    s->v0[0] = model->v0;
    s->load[0] = model->load_scale;
    /* Springpot first, then the spring: x'' = s f - c D^a x - q(x), the
     * Duffing model's own order of operations. */
    st = fd_system_add_springpot(s, 0, FD_GROUND, model->c, model->op);
    if (st == FD_OK) {
        const fd_element spring = {.kind = FD_ELEMENT_SPRING,
                                   .a = 0,
                                   .b = FD_GROUND,
                                   .k = model->omega0 * model->omega0,
                                   .e3 = model->eps};
        st = add_element(s, &spring, "fd_system_add_spring");
    }
    if (st != FD_OK) {
        fd_system_free(&s);
        return st;
    }
    *out = s;
    return FD_OK;
}
