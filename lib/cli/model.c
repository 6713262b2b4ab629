/* SPDX-License-Identifier: MIT */
/* The model-file parser of model.h. One pass reads and checks every line on
 * its own (keyword, names, keys, numbers, ranges); names are resolved after
 * the last line (a DOF may be used before its line), each error still
 * naming the line it came from. */
#include "model.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "lines.h"
#include "number.h"

#define GROUND ((size_t)-1)
#define MAX_FIELDS 8

typedef enum keyword {
    KW_DOF,
    KW_SPRING,
    KW_DASHPOT,
    KW_SPRINGPOT,
    KW_LOAD,
    KW_BASE,
    KW_OBSERVE,
} keyword;

/* What each declaration takes: its names, its keys (required first). */
typedef struct grammar {
    const char *word;
    size_t names;
    const char *names_shown;
    const char *keys[4];
    size_t required;
} grammar;

static const grammar GRAMMAR[] = {
    [KW_DOF] = {"dof", 1, "NAME", {"mass", "x0", "v0"}, 1},
    [KW_SPRING] = {"spring", 2, "A B", {"k", "e3"}, 1},
    [KW_DASHPOT] = {"dashpot", 2, "A B", {"c"}, 1},
    [KW_SPRINGPOT] = {"springpot", 2, "A B", {"c", "alpha"}, 2},
    [KW_LOAD] = {"load", 1, "NAME", {"scale"}, 1},
    [KW_BASE] = {"base", 0, "", {NULL}, 0},
    [KW_OBSERVE] = {"observe", 3, "NAME A B", {NULL}, 0},
};
#define KEYWORDS (sizeof GRAMMAR / sizeof GRAMMAR[0])

/* One declaration as read, its names unresolved. */
typedef struct decl {
    keyword kw;
    size_t line;
    char name[3][CLI_MODEL_NAME_MAX + 1];
    double value[4]; /* by the grammar's key order; NAN if not given */
} decl;

typedef struct parser {
    const char *cmd, *path;
    decl *d;
    size_t n, cap;
} parser;

/* An error at `line` of the file (0: the file as a whole). */
#define bad(r, line, ...) cli_file_error((r)->cmd, "model", (r)->path, (line), __VA_ARGS__)

static int is_blank(char c) { return c == ' ' || c == '\t'; }

static int name_ok(const char *s, size_t len)
{
    if (len == 0 || !((s[0] >= 'A' && s[0] <= 'Z') || (s[0] >= 'a' && s[0] <= 'z') || s[0] == '_'))
        return 0;
    for (size_t i = 1; i < len; ++i)
        if (!((s[i] >= 'A' && s[i] <= 'Z') || (s[i] >= 'a' && s[i] <= 'z') ||
              (s[i] >= '0' && s[i] <= '9') || s[i] == '_'))
            return 0;
    return 1;
}

/* One field [s, s + len) of a line: a name or key=value of declaration d. */
static int field(const parser *p, decl *d, size_t *names, const char *s, size_t len)
{
    const grammar *g = &GRAMMAR[d->kw];
    const char *eq = memchr(s, '=', len);
    const int shown = (int)(len < 60 ? len : 60);
    if (!eq) {
        if (d->value[0] == d->value[0] || d->value[1] == d->value[1] ||
            d->value[2] == d->value[2] || d->value[3] == d->value[3])
            return bad(p, d->line, "'%.*s': the names come before the key=value fields",
                       shown, s);
        if (*names == g->names)
            return bad(p, d->line, "%s takes %zu name%s (%s), got more", g->word, g->names,
                       g->names == 1 ? "" : "s", g->names ? g->names_shown : "none");
        if (len > CLI_MODEL_NAME_MAX)
            return bad(p, d->line, "a name longer than %d characters", CLI_MODEL_NAME_MAX);
        if (!name_ok(s, len))
            return bad(p, d->line, "'%.*s' is not a name ([A-Za-z_][A-Za-z0-9_]*)", shown, s);
        memcpy(d->name[*names], s, len);
        d->name[*names][len] = '\0';
        ++*names;
        return CLI_EXIT_OK;
    }
    const size_t klen = (size_t)(eq - s);
    size_t k = 0;
    while (k < 4 && g->keys[k] && !(strlen(g->keys[k]) == klen && memcmp(g->keys[k], s, klen) == 0))
        ++k;
    if (k == 4 || !g->keys[k]) {
        char keys[64] = "";
        for (size_t j = 0; j < 4 && g->keys[j]; ++j) {
            strcat(keys, j ? ", " : "");
            strcat(keys, g->keys[j]);
        }
        return bad(p, d->line, "%s has no key '%.*s' (%s)", g->word, (int)(klen < 40 ? klen : 40),
                   s, *keys ? keys : "it takes none");
    }
    if (d->value[k] == d->value[k])
        return bad(p, d->line, "key '%s' given twice", g->keys[k]);
    const char *v = eq + 1;
    const size_t vlen = len - klen - 1;
    const cli_num why = cli_real(v, vlen, &d->value[k]);
    if (why != CLI_NUM_OK) {
        d->value[k] = NAN;
        return bad(p, d->line, "%s='%.*s' %s", g->keys[k], (int)(vlen < 40 ? vlen : 40), v,
                   cli_num_reason(why));
    }
    return CLI_EXIT_OK;
}

/* The ranges of one declaration's values. */
static int check_values(const parser *p, const decl *d)
{
    const double *v = d->value;
    switch (d->kw) {
    case KW_DOF:
        return v[0] > 0.0 ? CLI_EXIT_OK : bad(p, d->line, "mass must be > 0, got %g", v[0]);
    case KW_SPRING:
        return v[0] >= 0.0 ? CLI_EXIT_OK : bad(p, d->line, "k must be >= 0, got %g", v[0]);
    case KW_DASHPOT:
        return v[0] >= 0.0 ? CLI_EXIT_OK : bad(p, d->line, "c must be >= 0, got %g", v[0]);
    case KW_SPRINGPOT:
        if (!(v[0] >= 0.0))
            return bad(p, d->line, "c must be >= 0, got %g", v[0]);
        return v[1] > 0.0 && v[1] < 1.0 ? CLI_EXIT_OK
                                        : bad(p, d->line, "alpha must be in (0, 1), got %g", v[1]);
    default:
        return CLI_EXIT_OK;
    }
}

/* Parse one line into a new declaration (or nothing: blank or comment). */
static int parse_line(parser *p, const char *text, size_t len, size_t line)
{
    const char *hash = memchr(text, '#', len);
    if (hash)
        len = (size_t)(hash - text);
    size_t i = 0, nfields = 0;
    const char *start[MAX_FIELDS + 1];
    size_t flen[MAX_FIELDS + 1];
    while (i < len) {
        while (i < len && is_blank(text[i]))
            ++i;
        if (i == len)
            break;
        const size_t from = i;
        while (i < len && !is_blank(text[i]))
            ++i;
        if (nfields == MAX_FIELDS + 1)
            return bad(p, line, "too many fields");
        start[nfields] = text + from;
        flen[nfields++] = i - from;
    }
    if (nfields == 0)
        return CLI_EXIT_OK;
    size_t kw = 0;
    while (kw < KEYWORDS && !(strlen(GRAMMAR[kw].word) == flen[0] &&
                              memcmp(GRAMMAR[kw].word, start[0], flen[0]) == 0))
        ++kw;
    if (kw == KEYWORDS) {
        /* Non-ASCII bytes shown as \xNN: an invisible character (a stray
         * byte-order mark, a no-break space) must be seen to be found. */
        char shown[4 * 40 + 1];
        size_t n = 0;
        for (size_t k = 0; k < flen[0] && k < 40; ++k) {
            const unsigned char ch = (unsigned char)start[0][k];
            n += (size_t)snprintf(shown + n, sizeof shown - n, ch < 0x80 ? "%c" : "\\x%02X", ch);
        }
        return bad(p, line, "unknown declaration '%s' (dof, spring, dashpot, springpot, load, "
                            "base, observe)",
                   shown);
    }
    if (p->n == p->cap) {
        const size_t cap = p->cap ? 2 * p->cap : 64;
        decl *grown = realloc(p->d, cap * sizeof *grown);
        if (!grown)
            return bad(p, line, "out of memory");
        p->d = grown;
        p->cap = cap;
    }
    decl *d = &p->d[p->n];
    memset(d, 0, sizeof *d);
    d->kw = (keyword)kw;
    d->line = line;
    for (int k = 0; k < 4; ++k)
        d->value[k] = NAN;
    size_t names = 0;
    for (size_t f = 1; f < nfields; ++f) {
        const int rc = field(p, d, &names, start[f], flen[f]);
        if (rc != CLI_EXIT_OK)
            return rc;
    }
    const grammar *g = &GRAMMAR[kw];
    if (names < g->names)
        return bad(p, line, "%s needs %zu name%s (%s), got %zu", g->word, g->names,
                   g->names == 1 ? "" : "s", g->names_shown, names);
    for (size_t k = 0; k < g->required; ++k)
        if (d->value[k] != d->value[k])
            return bad(p, line, "%s needs %s=...", g->word, g->keys[k]);
    const int rc = check_values(p, d);
    if (rc == CLI_EXIT_OK)
        ++p->n;
    return rc;
}

/* ---- Resolving names ---- */

/* DOF names sorted, for lookups in O(log n): a model may have 1e5 DOFs and
 * 1e6 lines. */
typedef struct named {
    const char *name;
    size_t index, line;
} named;

typedef struct names {
    named *order;
    size_t n;
} names;

static int by_name(const void *x, const void *y)
{
    const named *a = x, *b = y;
    const int c = strcmp(a->name, b->name);
    return c ? c : (a->index > b->index) - (a->index < b->index);
}

static size_t find_dof(const names *nm, const char *name)
{
    size_t lo = 0, hi = nm->n;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        const int c = strcmp(nm->order[mid].name, name);
        if (c == 0)
            return nm->order[mid].index;
        if (c < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return GROUND - 1; /* not found */
}

/* A DOF name or `ground` (if allowed) at declaration d. */
static int resolve(const parser *p, const decl *d, const names *nm, const char *name,
                   int ground_ok, size_t *out)
{
    if (strcmp(name, "ground") == 0) {
        if (!ground_ok)
            return bad(p, d->line, "'ground' cannot be used here");
        *out = GROUND;
        return CLI_EXIT_OK;
    }
    *out = find_dof(nm, name);
    return *out == GROUND - 1 ? bad(p, d->line, "'%s' is not a declared dof", name)
                              : CLI_EXIT_OK;
}

static int build(parser *p, cli_model *m, names *nm)
{
    size_t dofs = 0, elements = 0, observed = 0, loads = 0, bases = 0;
    for (size_t k = 0; k < p->n; ++k) {
        dofs += p->d[k].kw == KW_DOF;
        elements += p->d[k].kw == KW_SPRING || p->d[k].kw == KW_DASHPOT ||
                    p->d[k].kw == KW_SPRINGPOT;
        observed += p->d[k].kw == KW_OBSERVE;
        loads += p->d[k].kw == KW_LOAD;
        bases += p->d[k].kw == KW_BASE;
    }
    if (dofs == 0)
        return bad(p, 0, p->n ? "no dof line: a model needs a degree of freedom"
                              : "empty: no declaration");
    if (dofs > FD_SYSTEM_MAX_DOFS)
        return bad(p, 0, "more than %d dofs", FD_SYSTEM_MAX_DOFS);
    if (loads + bases == 0)
        return bad(p, 0, "no load or base line: the load w(t) would act on nothing");
    m->dof = calloc(dofs, sizeof *m->dof);
    m->element = calloc(elements ? elements : 1, sizeof *m->element);
    m->obs = calloc(observed ? observed : 1, sizeof *m->obs);
    nm->order = calloc(dofs > observed ? dofs : observed, sizeof *nm->order);
    int rc = m->dof && m->element && m->obs && nm->order
                 ? CLI_EXIT_OK
                 : bad(p, 0, "out of memory");
    /* DOFs first, in order, so that every later line can name any of them. */
    size_t base_line = 0;
    for (size_t k = 0; k < p->n && rc == CLI_EXIT_OK; ++k) {
        const decl *d = &p->d[k];
        if (d->kw == KW_BASE) {
            if (base_line)
                rc = bad(p, d->line, "base given twice (first on line %zu)", base_line);
            base_line = d->line;
        }
        if (d->kw != KW_DOF || rc != CLI_EXIT_OK)
            continue;
        if (strcmp(d->name[0], "ground") == 0) {
            rc = bad(p, d->line, "'ground' is reserved: it names the fixed ground");
            break;
        }
        cli_model_dof *dof = &m->dof[m->dofs];
        nm->order[m->dofs] = (named){dof->name, m->dofs, d->line};
        ++m->dofs;
        memcpy(dof->name, d->name[0], sizeof dof->name);
        dof->mass = d->value[0];
        dof->x0 = d->value[1] == d->value[1] ? d->value[1] : 0.0;
        dof->v0 = d->value[2] == d->value[2] ? d->value[2] : 0.0;
        dof->load = 0.0;
    }
    if (rc == CLI_EXIT_OK) {
        nm->n = m->dofs;
        qsort(nm->order, nm->n, sizeof *nm->order, by_name);
        for (size_t i = 1; i < nm->n && rc == CLI_EXIT_OK; ++i) {
            const named *a = &nm->order[i - 1], *b = &nm->order[i]; /* a first in the file */
            if (strcmp(a->name, b->name) == 0)
                rc = bad(p, b->line, "dof '%s' declared twice (first on line %zu)", b->name,
                         a->line);
        }
    }
    for (size_t k = 0; k < p->n && rc == CLI_EXIT_OK; ++k) {
        const decl *d = &p->d[k];
        size_t a = 0, b = 0;
        switch (d->kw) {
        case KW_SPRING:
        case KW_DASHPOT:
        case KW_SPRINGPOT:
            rc = resolve(p, d, nm, d->name[0], 1, &a);
            if (rc == CLI_EXIT_OK)
                rc = resolve(p, d, nm, d->name[1], 1, &b);
            if (rc == CLI_EXIT_OK && a == b)
                rc = bad(p, d->line, "the element joins %s to itself", d->name[0]);
            if (rc == CLI_EXIT_OK) {
                /* The library wants a DOF first; every element's force is odd
                 * in d, so swapping the ends changes nothing. */
                if (a == GROUND) {
                    a = b;
                    b = GROUND;
                }
                m->element[m->elements++] = (cli_model_element){
                    d->kw == KW_SPRING    ? CLI_MODEL_SPRING
                    : d->kw == KW_DASHPOT ? CLI_MODEL_DASHPOT
                                          : CLI_MODEL_SPRINGPOT,
                    a,
                    b,
                    d->kw == KW_SPRING ? d->value[0] : 0.0,
                    d->kw == KW_SPRING && d->value[1] == d->value[1] ? d->value[1] : 0.0,
                    d->kw == KW_SPRING ? 0.0 : d->value[0],
                    d->kw == KW_SPRINGPOT ? d->value[1] : 0.0,
                    d->line};
            }
            break;
        case KW_LOAD:
            rc = resolve(p, d, nm, d->name[0], 0, &a);
            if (rc == CLI_EXIT_OK) {
                m->dof[a].load += d->value[0];
                if (!isfinite(m->dof[a].load))
                    rc = bad(p, d->line, "the load scales of '%s' add up beyond a double",
                             d->name[0]);
            }
            break;
        case KW_OBSERVE:
            if (strcmp(d->name[0], "ground") == 0 || find_dof(nm, d->name[0]) != GROUND - 1)
                rc = bad(p, d->line, "observed quantity '%s': the name is taken by a dof",
                         d->name[0]);
            if (rc == CLI_EXIT_OK)
                rc = resolve(p, d, nm, d->name[1], 0, &a);
            if (rc == CLI_EXIT_OK)
                rc = resolve(p, d, nm, d->name[2], 1, &b);
            if (rc == CLI_EXIT_OK && a == b)
                rc = bad(p, d->line, "'%s' observes %s minus itself", d->name[0], d->name[1]);
            if (rc == CLI_EXIT_OK) {
                cli_model_observed *o = &m->obs[m->observed++];
                memcpy(o->name, d->name[0], sizeof o->name);
                o->a = a;
                o->b = b;
                o->line = d->line;
            }
            break;
        default:
            break;
        }
    }
    /* Observed names unique (the DOF index is no longer needed). */
    if (rc == CLI_EXIT_OK && m->observed > 1) {
        for (size_t o = 0; o < m->observed; ++o)
            nm->order[o] = (named){m->obs[o].name, o, m->obs[o].line};
        qsort(nm->order, m->observed, sizeof *nm->order, by_name);
        for (size_t i = 1; i < m->observed && rc == CLI_EXIT_OK; ++i)
            if (strcmp(nm->order[i - 1].name, nm->order[i].name) == 0)
                rc = bad(p, nm->order[i].line,
                         "observed quantity '%s' declared twice (first on line %zu)",
                         nm->order[i].name, nm->order[i - 1].line);
    }
    if (rc == CLI_EXIT_OK && base_line)
        for (size_t i = 0; i < m->dofs; ++i)
            m->dof[i].load -= m->dof[i].mass;
    return rc;
}

void cli_model_free(cli_model *m)
{
    free(m->dof);
    free(m->element);
    free(m->obs);
    memset(m, 0, sizeof *m);
}

int cli_model_read(const char *cmd, FILE *fp, const char *path, cli_model *out)
{
    parser p = {cmd, path, NULL, 0, 0};
    cli_lines *lines = malloc(sizeof *lines);
    if (!lines)
        return bad(&p, 0, "out of memory");
    cli_lines_init(lines, fp);
    int rc = CLI_EXIT_OK;
    cli_line got;
    while (rc == CLI_EXIT_OK && (got = cli_lines_next(lines)) != CLI_LINE_END) {
        const size_t at = lines->number + 1;
        if (got == CLI_LINE_TOO_LONG)
            rc = bad(&p, at, "line too long (over %d characters)", CLI_LINE_MAX);
        else if (got == CLI_LINE_NUL)
            rc = bad(&p, at, "a NUL byte: not a text file");
        else if (got == CLI_LINE_ERROR)
            rc = bad(&p, 0, "read error: %s", strerror(errno));
        else if (lines->number > CLI_MODEL_MAX_LINES)
            rc = bad(&p, lines->number, "more than %d lines", CLI_MODEL_MAX_LINES);
        else if (!cli_utf8_valid(lines->text, lines->len))
            rc = bad(&p, lines->number, "not UTF-8 text");
        else if (lines->number == 1 && lines->len >= 3 && memcmp(lines->text, "\xEF\xBB\xBF", 3) == 0)
            /* A byte-order mark, as some Windows editors write: not text. */
            rc = parse_line(&p, lines->text + 3, lines->len - 3, 1);
        else
            rc = parse_line(&p, lines->text, lines->len, lines->number);
    }
    free(lines);
    cli_model m = {0, 0, 0, NULL, NULL, NULL};
    names nm = {NULL, 0};
    if (rc == CLI_EXIT_OK)
        rc = build(&p, &m, &nm);
    free(nm.order);
    free(p.d);
    if (rc == CLI_EXIT_OK)
        *out = m;
    else
        cli_model_free(&m);
    return rc;
}

int cli_model_load(const char *cmd, const char *path, cli_model *out)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return cli_usage_error(cmd, "model", "%s: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(fp), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(fp);
        return cli_usage_error(cmd, "model", "%s: is a directory, not a file", path);
    }
    const int rc = cli_model_read(cmd, fp, path, out);
    fclose(fp);
    return rc;
}
