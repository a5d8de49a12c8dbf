/* Attribute values to radio materials: a user's table file ("VALUE MATERIAL" lines) before the built-in table of
 * common OpenStreetMap building:material and roof:material values. */
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "material_map.h"

static const struct {
  const char *value;
  int material;
} builtin[] = {
    {"stone", TBLD_MATERIAL_MARBLE},          {"sandstone", TBLD_MATERIAL_MARBLE},
    {"limestone", TBLD_MATERIAL_MARBLE},      {"granite", TBLD_MATERIAL_MARBLE},
    {"slate", TBLD_MATERIAL_MARBLE},          {"timber", TBLD_MATERIAL_WOOD},
    {"timber_framing", TBLD_MATERIAL_WOOD},   {"steel", TBLD_MATERIAL_METAL},
    {"aluminium", TBLD_MATERIAL_METAL},       {"copper", TBLD_MATERIAL_METAL},
    {"tin", TBLD_MATERIAL_METAL},             {"metal_sheet", TBLD_MATERIAL_METAL},
    {"plaster", TBLD_MATERIAL_PLASTERBOARD},  {"cement_block", TBLD_MATERIAL_CONCRETE},
    {"reinforced_concrete", TBLD_MATERIAL_CONCRETE}, {"roof_tiles", TBLD_MATERIAL_BRICK},
    {"tiles", TBLD_MATERIAL_BRICK},           {"mirror", TBLD_MATERIAL_GLASS}};

/* s without leading and trailing blanks, lower case, into buf (n bytes). */
static const char *clean(const char *s, char *buf, size_t n) {
  while (isspace((unsigned char)*s)) s++;
  size_t k = 0;
  for (; *s && k + 1 < n; s++) buf[k++] = (char)tolower((unsigned char)*s);
  while (k && isspace((unsigned char)buf[k - 1])) k--;
  buf[k] = 0;
  return buf;
}

int tbld__material_map_lookup(const tbld__material_map *t, const char *value) {
  char v[128];
  clean(value, v, sizeof v);
  for (size_t i = 0; t && i < t->n; i++)
    if (!strcmp(t->value[i], v)) return t->material[i];
  int m = tbld_material_from_name(v);
  if (m > 0) return m;
  for (size_t i = 0; i < sizeof builtin / sizeof *builtin; i++)
    if (!strcmp(builtin[i].value, v)) return builtin[i].material;
  return -1;
}

/* Line `line` (number ln) of the table: VALUE, then one of ' ', '\t', '=', ',', then MATERIAL. */
static int table_line(tbld_context *ctx, const char *path, size_t ln, char *line, tbld__material_map *t) {
  char *hash = strchr(line, '#');
  if (hash) *hash = 0;
  char *cut = line + strcspn(line, "=,\t ");
  while (isspace((unsigned char)*line)) line++, cut = line + strcspn(line, "=,\t ");
  if (!*line) return TBLD_OK;
  char v[128], m[128];
  char *rest = *cut ? cut + 1 : cut;
  *cut = 0;
  while (*rest == ' ' || *rest == '\t' || *rest == '=' || *rest == ',') rest++;
  clean(line, v, sizeof v), clean(rest, m, sizeof m);
  int code = tbld_material_from_name(m);
  char names[256];
  if (code < 0)
    return tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: '%s' is no ITU radio material (one of %s)", path, ln, m,
                       tbld__material_names(names, sizeof names));
  void **const arrays[] = {(void **)&t->value, (void **)&t->material};
  const size_t elem[] = {sizeof *t->value, sizeof *t->material};
  if (!tbld__grow_arrays(&t->cap, t->n + 1, arrays, elem, 2)) return TBLD_ENOMEM;
  if (!(t->value[t->n] = malloc(strlen(v) + 1))) return TBLD_ENOMEM;
  strcpy(t->value[t->n], v), t->material[t->n++] = (uint8_t)code;
  return TBLD_OK;
}

int tbld__material_map_read(tbld_context *ctx, const char *path, tbld__material_map *t) {
  memset(t, 0, sizeof *t);
  struct stat st;
  if (stat(path, &st) == 0 && !S_ISREG(st.st_mode))
    return tbld__error(ctx, TBLD_EIO, "%s: the material table is not a regular file", path);
  FILE *f = fopen(path, "rb");
  if (!f) return tbld__error(ctx, TBLD_EIO, "%s: cannot open the material table: %s", path, strerror(errno));
  char line[1024];
  size_t ln = 0;
  int rc = TBLD_OK;
  while (rc == TBLD_OK && fgets(line, sizeof line, f)) ln++, rc = table_line(ctx, path, ln, line, t);
  fclose(f);
  if (rc == TBLD_ENOMEM) rc = tbld__error(ctx, rc, "%s: out of memory", path);
  if (rc != TBLD_OK) tbld__material_map_free(t);
  return rc;
}

void tbld__material_map_free(tbld__material_map *t) {
  for (size_t i = 0; i < t->n; i++) free(t->value[i]);
  free(t->value), free(t->material);
  memset(t, 0, sizeof *t);
}
