/* PLY reader: ASCII and binary (both byte orders), any scalar types, polygon lists, label/object/material faces. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "io_internal.h"

enum { T_NONE, T_I8, T_U8, T_I16, T_U16, T_I32, T_U32, T_F32, T_F64 };
enum { MAX_ELEMENTS = 32, MAX_PROPS = 64, MAX_POLY = 1 << 20 };

typedef struct {
  char name[64];
  int type;       /* scalar type, or the item type of a list */
  int count_type; /* T_NONE for scalars */
} prop;

typedef struct {
  char name[64];
  unsigned long long count;
  prop props[MAX_PROPS];
  int nprops;
} element;

typedef struct {
  tbld_context *ctx;
  const char *path;
  int format; /* 0 ascii, 1 little, 2 big */
  const unsigned char *p, *end;
  tbld__lex L; /* ascii data */
  element el[MAX_ELEMENTS];
  int nel;
  int vdone; /* the vertex element has been read: indices can be checked at once */
  const tbld__blob *blob; /* the whole file, for progress */
} ply;

static int type_of(const char *s, size_t n) {
  static const struct { const char *name; int t; } tab[] = {
      {"char", T_I8},   {"int8", T_I8},    {"uchar", T_U8},  {"uint8", T_U8},    {"short", T_I16},
      {"int16", T_I16}, {"ushort", T_U16}, {"uint16", T_U16}, {"int", T_I32},     {"int32", T_I32},
      {"uint", T_U32},  {"uint32", T_U32}, {"float", T_F32}, {"float32", T_F32}, {"double", T_F64},
      {"float64", T_F64}};
  for (size_t i = 0; i < sizeof tab / sizeof *tab; i++)
    if (tbld__tok_is(s, n, tab[i].name)) return tab[i].t;
  return T_NONE;
}
static size_t type_size(int t) {
  static const size_t sz[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};
  return sz[t];
}
static int is_integer_type(int t) { return t >= T_I8 && t <= T_U32; }

/* Reads one scalar of type t as a double; 0 on truncation or bad text. */
static int scalar(ply *P, int t, double *out) {
  if (P->format == 0) return tbld__lex_double(&P->L, out);
  size_t n = type_size(t);
  if ((size_t)(P->end - P->p) < n) return 0;
  unsigned char b[8];
  for (size_t i = 0; i < n; i++) b[i] = P->p[P->format == 1 ? i : n - 1 - i];
  P->p += n;
  uint64_t u = 0;
  for (size_t i = 0; i < n; i++) u |= (uint64_t)b[i] << (8 * i);
  switch (t) {
    case T_I8: *out = (int8_t)u; break;
    case T_U8: *out = (uint8_t)u; break;
    case T_I16: *out = (int16_t)u; break;
    case T_U16: *out = (uint16_t)u; break;
    case T_I32: *out = (int32_t)u; break;
    case T_U32: *out = (uint32_t)u; break;
    case T_F32: {
      uint32_t v = (uint32_t)u;
      float f;
      memcpy(&f, &v, 4);
      *out = f;
      break;
    }
    default: memcpy(out, &u, 8); break;
  }
  return 1;
}

static int bad(ply *P, const char *what, const element *e, unsigned long long i) {
  if (P->format == 0)
    return tbld__error(P->ctx, TBLD_EFORMAT, "%s: line %zu: element '%s' #%llu: %s", P->path, P->L.line, e->name, i, what);
  return tbld__error(P->ctx, TBLD_EFORMAT, "%s: element '%s' #%llu: %s", P->path, e->name, i, what);
}

static int header(ply *P, const tbld__blob *b, tbld__soup *s) {
  tbld__lex L = {b->data, b->data + b->size, 1};
  const char *t;
  size_t n;
  if (!tbld__lex_token(&L, 0, &t, &n) || !tbld__tok_is(t, n, "ply"))
    return tbld__error(P->ctx, TBLD_EFORMAT, "%s: not a PLY file (no 'ply' magic)", P->path);
  P->format = -1;
  for (;;) {
    tbld__lex_skip_line(&L);
    if (!tbld__lex_token(&L, 0, &t, &n))
      return tbld__error(P->ctx, TBLD_EFORMAT, "%s: the PLY header has no end_header", P->path);
    size_t line = L.line;
    if (tbld__tok_is(t, n, "end_header")) {
      tbld__lex_skip_line(&L);
      P->p = (const unsigned char *)L.p;
      P->end = (const unsigned char *)L.end;
      P->L = L;
      break;
    }
    if (tbld__tok_is(t, n, "comment")) {
      const char *eol = memchr(L.p, '\n', (size_t)(L.end - L.p));
      if (tbld__parse_origin(L.p, eol ? eol : L.end, s->origin)) s->has_origin = 1;
      continue;
    }
    if (tbld__tok_is(t, n, "obj_info")) continue;
    if (tbld__tok_is(t, n, "format")) {
      if (!tbld__lex_token(&L, 0, &t, &n)) return tbld__error(P->ctx, TBLD_EFORMAT, "%s: line %zu: format without a value", P->path, line);
      if (tbld__tok_is(t, n, "ascii")) P->format = 0;
      else if (tbld__tok_is(t, n, "binary_little_endian")) P->format = 1;
      else if (tbld__tok_is(t, n, "binary_big_endian")) P->format = 2;
      else return tbld__error(P->ctx, TBLD_EFORMAT, "%s: line %zu: unknown PLY format '%.*s'", P->path, line, (int)n, t);
      continue;
    }
    if (tbld__tok_is(t, n, "element")) {
      if (P->nel == MAX_ELEMENTS)
        return tbld__error(P->ctx, TBLD_EFORMAT, "%s: line %zu: more than %d elements", P->path, line, MAX_ELEMENTS);
      element *e = &P->el[P->nel++];
      long long c;
      if (!tbld__lex_token(&L, 0, &t, &n) || n >= sizeof e->name || !tbld__lex_int(&L, &c) || c < 0)
        return tbld__error(P->ctx, TBLD_EFORMAT, "%s: line %zu: bad element line (want 'element NAME COUNT')", P->path, line);
      memcpy(e->name, t, n);
      e->name[n] = '\0';
      e->count = (unsigned long long)c;
      continue;
    }
    if (tbld__tok_is(t, n, "property")) {
      if (P->nel == 0) return tbld__error(P->ctx, TBLD_EFORMAT, "%s: line %zu: property before any element", P->path, line);
      element *e = &P->el[P->nel - 1];
      if (e->nprops == MAX_PROPS)
        return tbld__error(P->ctx, TBLD_EFORMAT, "%s: line %zu: more than %d properties", P->path, line, MAX_PROPS);
      prop *pr = &e->props[e->nprops++];
      memset(pr, 0, sizeof *pr);
      if (!tbld__lex_token(&L, 0, &t, &n)) return tbld__error(P->ctx, TBLD_EFORMAT, "%s: line %zu: empty property", P->path, line);
      if (tbld__tok_is(t, n, "list")) {
        const char *t2;
        size_t n2;
        if (!tbld__lex_token(&L, 0, &t, &n) || !tbld__lex_token(&L, 0, &t2, &n2) ||
            !(pr->count_type = type_of(t, n)) || !(pr->type = type_of(t2, n2)) || !is_integer_type(pr->count_type))
          return tbld__error(P->ctx, TBLD_EFORMAT, "%s: line %zu: bad list property types", P->path, line);
      } else if (!(pr->type = type_of(t, n))) {
        return tbld__error(P->ctx, TBLD_EFORMAT, "%s: line %zu: unknown property type '%.*s'", P->path, line, (int)n, t);
      }
      if (!tbld__lex_token(&L, 0, &t, &n) || n >= sizeof pr->name)
        return tbld__error(P->ctx, TBLD_EFORMAT, "%s: line %zu: property without a name", P->path, line);
      memcpy(pr->name, t, n);
      pr->name[n] = '\0';
      continue;
    }
    return tbld__error(P->ctx, TBLD_EFORMAT, "%s: line %zu: unknown PLY header keyword '%.*s'", P->path, line, (int)n, t);
  }
  if (P->format < 0) return tbld__error(P->ctx, TBLD_EFORMAT, "%s: the PLY header has no format line", P->path);
  for (int i = 0; i < P->nel; i++) /* rows of nothing: a count no data can bound, read for ever */
    if (P->el[i].count && !P->el[i].nprops)
      return tbld__error(P->ctx, TBLD_EFORMAT, "%s: the PLY header's element '%s' has %llu rows but no property",
                         P->path, P->el[i].name, P->el[i].count);
  return TBLD_OK;
}

static int find(const element *e, const char *name) {
  for (int i = 0; i < e->nprops; i++)
    if (!strcmp(e->props[i].name, name)) return i;
  return -1;
}

/* What is wrong with a face of np corners and these label, object and material values; NULL if nothing. */
static const char *face_error(size_t np, double lab, double obj, double mat) {
  if (np < 3) return "a face has fewer than 3 vertices";
  if (lab < 0 || lab > 255 || lab != floor(lab)) return "the label is not an integer in 0..255";
  if (obj < INT32_MIN || obj > INT32_MAX || obj != floor(obj)) return "the object id is not a 32-bit integer";
  if (!(mat >= 0 && mat < TBLD_MATERIAL_COUNT && mat == floor(mat)))
    return "the material is not an integer in 0..14 (the ITU materials named in the header comment)";
  return NULL;
}

static int read_element(ply *P, const element *e, tbld__soup *s) {
  int is_vertex = !strcmp(e->name, "vertex"), is_face = !strcmp(e->name, "face");
  int px = -1, py = -1, pz = -1, pidx = -1, plab = -1, pobj = -1, pmat = -1;
  if (is_vertex) {
    px = find(e, "x"), py = find(e, "y"), pz = find(e, "z");
    if ((px < 0 || py < 0 || pz < 0) && e->count)
      return tbld__error(P->ctx, TBLD_EFORMAT, "%s: the vertex element lacks an x, y or z property", P->path);
  }
  if (is_face) {
    pidx = find(e, "vertex_indices");
    if (pidx < 0) pidx = find(e, "vertex_index");
    if ((pidx < 0 || !e->props[pidx].count_type) && e->count)
      return tbld__error(P->ctx, TBLD_EFORMAT, "%s: the face element lacks a vertex_indices list", P->path);
    plab = find(e, "label");
    pobj = find(e, "object");
    pmat = find(e, "material");
  }
  uint32_t *poly = NULL;
  size_t pcap = 0;
  int rc = TBLD_OK;
  for (unsigned long long i = 0; i < e->count && rc == TBLD_OK; i++) {
    if ((rc = tbld__read_step(P->ctx, P->blob, P->format ? (const void *)P->p : P->L.p, (size_t)i)) != TBLD_OK) break;
    double v[3] = {0, 0, 0}, lab = 0, obj = -1, mat = 0;
    size_t np = 0;
    for (int k = 0; k < e->nprops && rc == TBLD_OK; k++) {
      const prop *pr = &e->props[k];
      double x;
      if (!pr->count_type) {
        if (!scalar(P, pr->type, &x)) {
          rc = bad(P, P->format ? "the file ends early (truncated)" : "a number is missing or malformed", e, i);
          break;
        }
        if (k == px) v[0] = x;
        else if (k == py) v[1] = x;
        else if (k == pz) v[2] = x;
        else if (k == plab) lab = x;
        else if (k == pobj) obj = x;
        else if (k == pmat) mat = x;
        continue;
      }
      double c;
      if (!scalar(P, pr->count_type, &c) || c < 0 || c != floor(c) || c > MAX_POLY) {
        rc = bad(P, "bad or missing list length", e, i);
        break;
      }
      size_t cnt = (size_t)c;
      if (k == pidx && !tbld__grow((void **)&poly, &pcap, cnt, sizeof *poly)) {
        rc = tbld__error(P->ctx, TBLD_ENOMEM, "%s: out of memory", P->path);
        break;
      }
      for (size_t j = 0; j < cnt; j++) {
        if (!scalar(P, pr->type, &x)) {
          rc = bad(P, P->format ? "the file ends early (truncated)" : "a list item is missing or malformed", e, i);
          break;
        }
        if (k != pidx) continue;
        if (x < 0 || x != floor(x) || x > UINT32_MAX) {
          rc = bad(P, "a vertex index is negative or not an integer", e, i);
          break;
        }
        if (P->vdone && x >= (double)s->m.nv) {
          char msg[96];
          snprintf(msg, sizeof msg, "vertex index %.0f is out of range (%zu vertices)", x, s->m.nv);
          rc = bad(P, msg, e, i);
          break;
        }
        poly[j] = (uint32_t)x;
      }
      if (k == pidx) np = cnt;
    }
    if (rc != TBLD_OK) break;
    if (P->format == 0) {
      if (!tbld__lex_eol(&P->L)) {
        rc = bad(P, "more values on its line than the header declares for one (or the header's element counts do "
                    "not match the file)", e, i);
        break;
      }
      tbld__lex_skip_line(&P->L);
    }
    if (is_vertex) {
      if (tbld__lmesh_vertex(&s->m, v[0], v[1], v[2]) != TBLD_OK) rc = tbld__error(P->ctx, TBLD_ENOMEM, "%s: out of memory", P->path);
    } else if (is_face) {
      const char *why = face_error(np, lab, obj, mat);
      s->m.material = why ? 0 : (uint8_t)mat;
      if (why) rc = bad(P, why, e, i);
      else if (tbld__lmesh_polygon(&s->m, poly, np, (uint8_t)lab, (int32_t)obj) != TBLD_OK)
        rc = tbld__error(P->ctx, TBLD_ENOMEM, "%s: out of memory", P->path);
    }
  }
  free(poly);
  if (is_vertex) P->vdone = 1;
  return rc;
}

/* After the last element only blanks (ASCII) or nothing (binary) may follow: more data means the header's counts
 * are wrong, or the file is two files in one. */
static int nothing_after(ply *P) {
  size_t left = 0;
  if (P->format) {
    left = (size_t)(P->end - P->p);
  } else {
    tbld__lex_blank(&P->L, 0);
    while (P->L.p < P->L.end && (*P->L.p == '\n' || *P->L.p == '\r')) P->L.p++, tbld__lex_blank(&P->L, 0);
    left = (size_t)(P->L.end - P->L.p);
  }
  if (!left) return TBLD_OK;
  return tbld__error(P->ctx, TBLD_EFORMAT, "%s: %zu bytes after the last element the header declares (the counts are "
                     "wrong, or more data was appended)", P->path, left);
}

int tbld__read_ply(tbld_context *ctx, const tbld__blob *b, tbld__soup *s) {
  ply *P = calloc(1, sizeof *P);
  if (!P) return tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory", s->path);
  P->ctx = ctx;
  P->path = s->path;
  P->blob = b;
  int rc = header(P, b, s);
  for (int i = 0; i < P->nel && rc == TBLD_OK; i++) {
    rc = read_element(P, &P->el[i], s);
  }
  if (rc == TBLD_OK) rc = nothing_after(P);
  for (size_t i = 0; rc == TBLD_OK && i < 3 * s->m.nt; i++)
    if (s->m.tri[i] >= s->m.nv)
      rc = tbld__error(ctx, TBLD_EFORMAT, "%s: face %zu uses vertex %u but the file has %zu vertices", s->path, i / 3,
                       s->m.tri[i], s->m.nv);
  free(P);
  return rc;
}
