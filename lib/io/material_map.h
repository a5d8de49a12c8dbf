/* Internal: attribute values to radio materials, from a table file and a built-in table (material_map.c). */
#ifndef TBLD_IO_MATERIAL_MAP_H
#define TBLD_IO_MATERIAL_MAP_H

#include "../core/internal.h"

typedef struct {
  char **value;      /* lower case, trimmed */
  uint8_t *material; /* TBLD_MATERIAL_* */
  size_t n, cap;
} tbld__material_map;

/* Reads a table file of "VALUE MATERIAL" lines; TBLD_EFORMAT naming the line for a material no ITU name. */
int tbld__material_map_read(tbld_context *ctx, const char *path, tbld__material_map *t);
/* The material of an attribute value (case and blanks ignored): the table's (t may be NULL), an ITU name, or
 * the built-in table's; -1 if none. */
int tbld__material_map_lookup(const tbld__material_map *t, const char *value);
void tbld__material_map_free(tbld__material_map *t);

#endif /* TBLD_IO_MATERIAL_MAP_H */
