/* OBJ and OFF readers (text): polygons split into fans, OBJ groups mapped back to labels, objects and
 * materials (usemtl of an ITU name). */
#include <stdlib.h>
#include <string.h>

#include "io_internal.h"

static int label_from_name(const char *s, size_t n) {
  for (int l = 0; l < TBLD_LABEL_COUNT; l++)
    if (tbld__tok_is(s, n, tbld_label_name(l))) return l;
  return -1;
}

/* An ITU material name, bare or as Sionna's exporters write it ("itu_marble"); -1 for any other name. */
int tbld__material_from_token(const char *s, size_t n) {
  if (n > 4 && !memcmp(s, "itu_", 4)) s += 4, n -= 4;
  for (int k = 1; k < TBLD_MATERIAL_COUNT; k++)
    if (tbld__tok_is(s, n, tbld_material_name(k))) return k;
  return -1;
}

/* "object_<n>" -> n, "terrain" -> -1; other names keep -1. */
static int32_t object_from_name(const char *s, size_t n) {
  if (n > 7 && !memcmp(s, "object_", 7)) {
    long long v = 0;
    for (size_t i = 7; i < n; i++) {
      if (s[i] < '0' || s[i] > '9' || v > INT32_MAX) return -1;
      v = v * 10 + (s[i] - '0');
    }
    return v <= INT32_MAX ? (int32_t)v : -1;
  }
  return -1;
}

static int grow_poly(uint32_t **poly, size_t *cap, size_t need) {
  return tbld__grow((void **)poly, cap, need, sizeof **poly);
}

int tbld__read_obj(tbld_context *ctx, const tbld__blob *b, tbld__soup *s) {
  tbld__lex L = {b->data, b->data + b->size, 1};
  uint8_t label = TBLD_LABEL_UNKNOWN;
  int32_t object = -1;
  uint32_t *poly = NULL;
  size_t pcap = 0;
  int rc = TBLD_OK;
  while (rc == TBLD_OK && L.p < L.end) {
    if ((rc = tbld__read_step(ctx, b, L.p, L.line)) != TBLD_OK) break;
    tbld__lex_blank(&L, 0);
    if (L.p < L.end && *L.p == '#') {
      const char *eol = memchr(L.p, '\n', (size_t)(L.end - L.p));
      if (tbld__parse_origin(L.p + 1, eol ? eol : L.end, s->origin)) s->has_origin = 1;
      tbld__lex_skip_line(&L);
      continue;
    }
    if (tbld__lex_eol(&L)) {
      tbld__lex_skip_line(&L);
      continue;
    }
    const char *t = L.p;
    while (L.p < L.end && *L.p != ' ' && *L.p != '\t' && *L.p != '\r' && *L.p != '\n') L.p++;
    size_t n = (size_t)(L.p - t);
    if (tbld__tok_is(t, n, "v")) {
      double x, y, z;
      if (!tbld__lex_double(&L, &x) || !tbld__lex_double(&L, &y) || !tbld__lex_double(&L, &z)) {
        rc = tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: a vertex needs three numbers", s->path, L.line);
        break;
      }
      if (tbld__lmesh_vertex(&s->m, x, y, z) != TBLD_OK) rc = tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory", s->path);
    } else if (tbld__tok_is(t, n, "f")) {
      size_t np = 0;
      while (!tbld__lex_eol(&L)) {
        long long k;
        if (!tbld__lex_int(&L, &k) || k == 0) {
          rc = tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: a face index is missing, zero or not an integer", s->path, L.line);
          break;
        }
        while (L.p < L.end && *L.p != ' ' && *L.p != '\t' && *L.p != '\r' && *L.p != '\n') L.p++; /* /vt/vn */
        long long idx = k > 0 ? k - 1 : (long long)s->m.nv + k;
        if (idx < 0 || idx >= (long long)s->m.nv) {
          rc = tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: face index %lld is out of range (%zu vertices so far)",
                           s->path, L.line, k, s->m.nv);
          break;
        }
        if (!grow_poly(&poly, &pcap, np + 1)) {
          rc = tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory", s->path);
          break;
        }
        poly[np++] = (uint32_t)idx;
      }
      if (rc != TBLD_OK) break;
      if (np < 3) {
        rc = tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: a face has fewer than 3 vertices", s->path, L.line);
        break;
      }
      if (tbld__lmesh_polygon(&s->m, poly, np, label, object) != TBLD_OK)
        rc = tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory", s->path);
    } else if (tbld__tok_is(t, n, "o") || tbld__tok_is(t, n, "g") || tbld__tok_is(t, n, "usemtl")) {
      tbld__lex_blank(&L, 0);
      const char *nm = L.p;
      while (L.p < L.end && *L.p != ' ' && *L.p != '\t' && *L.p != '\r' && *L.p != '\n') L.p++;
      size_t nn = (size_t)(L.p - nm);
      int mat = t[0] == 'u' ? tbld__material_from_token(nm, nn) : -1;
      if (t[0] == 'o') {
        object = object_from_name(nm, nn);
      } else if (t[0] == 'u') { /* an ITU material, or (files before materials) a label; else none */
        int l = mat < 0 ? label_from_name(nm, nn) : -1;
        if (l >= 0) label = (uint8_t)l;
        s->m.material = (uint8_t)(mat > 0 ? mat : TBLD_MATERIAL_NONE);
      } else {
        int l = label_from_name(nm, nn);
        if (l >= 0) label = (uint8_t)l;
      }
    }
    /* vt, vn, s, l, p, mtllib and the rest carry nothing a mesh needs */
    tbld__lex_skip_line(&L);
  }
  free(poly);
  return rc;
}

int tbld__read_off(tbld_context *ctx, const tbld__blob *b, tbld__soup *s) {
  tbld__lex L = {b->data, b->data + b->size, 1};
  const char *t;
  size_t n;
  /* the origin comment sits in the first lines */
  for (const char *c = strchr(b->data, '#'); c && c < b->data + b->size && c < b->data + 4096; c = strchr(c + 1, '#')) {
    const char *eol = strchr(c, '\n');
    if (tbld__parse_origin(c + 1, eol ? eol : b->data + b->size, s->origin)) {
      s->has_origin = 1;
      break;
    }
  }
  if (!tbld__lex_token(&L, 1, &t, &n) || n < 3 || memcmp(t + n - 3, "OFF", 3))
    return tbld__error(ctx, TBLD_EFORMAT, "%s: not an OFF file (no OFF keyword)", s->path);
  if (memchr(t, '4', n) || (n > 3 && t[n - 4] == 'n'))
    return tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: %.*s (not 3-D) files are not supported", s->path, (int)n, t);
  /* COFF/NOFF/STOFF extras (colours, normals, texture) are skipped with the rest of each vertex line */
  long long nv, nf, ne;
  const char *tk;
  size_t tn;
  tbld__lex save = L;
  if (tbld__lex_token(&L, 1, &tk, &tn) && tbld__tok_is(tk, tn, "BINARY"))
    return tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: binary OFF is not supported; convert it to ASCII OFF or PLY", s->path);
  L = save;
  /* counts may follow on the same line or the next, after comments */
  tbld__lex_skip_empty(&L);
  if (!tbld__lex_int(&L, &nv) || !tbld__lex_int(&L, &nf) || !tbld__lex_int(&L, &ne) || nv < 0 || nf < 0)
    return tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: bad OFF counts (want 'VERTICES FACES EDGES')", s->path, L.line);
  tbld__lex_skip_line(&L);
  for (long long i = 0; i < nv; i++) {
    double x, y, z;
    if (tbld__read_step(ctx, b, L.p, (size_t)i) != TBLD_OK) return TBLD_ECANCELED;
    tbld__lex_skip_empty(&L);
    if (L.p >= L.end)
      return tbld__error(ctx, TBLD_EFORMAT, "%s: the file ends after %lld of %lld vertices", s->path, i, nv);
    if (!tbld__lex_double(&L, &x) || !tbld__lex_double(&L, &y) || !tbld__lex_double(&L, &z))
      return tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: vertex %lld needs three numbers", s->path, L.line, i);
    if (tbld__lmesh_vertex(&s->m, x, y, z) != TBLD_OK) return tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory", s->path);
    tbld__lex_skip_line(&L);
  }
  uint32_t *poly = NULL;
  size_t pcap = 0;
  int rc = TBLD_OK;
  for (long long i = 0; i < nf && rc == TBLD_OK; i++) {
    long long k;
    if ((rc = tbld__read_step(ctx, b, L.p, (size_t)i)) != TBLD_OK) break;
    tbld__lex_skip_empty(&L);
    if (L.p >= L.end) {
      rc = tbld__error(ctx, TBLD_EFORMAT, "%s: the file ends after %lld of %lld faces", s->path, i, nf);
      break;
    }
    if (!tbld__lex_int(&L, &k) || k < 3 || k > (1 << 20)) {
      rc = tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: face %lld: bad vertex count (need at least 3)", s->path, L.line, i);
      break;
    }
    if (!grow_poly(&poly, &pcap, (size_t)k)) {
      rc = tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory", s->path);
      break;
    }
    for (long long j = 0; j < k; j++) {
      long long idx;
      if (!tbld__lex_int(&L, &idx) || idx < 0 || idx >= nv) {
        rc = tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: face %lld: a vertex index is missing or out of range (0..%lld)",
                         s->path, L.line, i, nv - 1);
        break;
      }
      poly[j] = (uint32_t)idx;
    }
    if (rc == TBLD_OK && tbld__lmesh_polygon(&s->m, poly, (size_t)k, TBLD_LABEL_UNKNOWN, -1) != TBLD_OK)
      rc = tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory", s->path);
    tbld__lex_skip_line(&L); /* optional face colour */
  }
  free(poly);
  return rc;
}
