/* tbld-solids MESH|DIR... -o OUT: third-party building meshes made closed solids and joined where they overlap. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char *usage =
    "usage: tbld-solids MESH|DIR... -o OUT [options]\n"
    "Makes building meshes closed solids (welded, planar holes capped, normals outward) and joins those that\n"
    "overlap or share walls into one union: the B of tbld-ustar (terrain + buildings). Each file is one\n"
    "building; with --parts-sep the files whose names agree up to SEP are the parts of one building. A\n"
    "directory stands for its mesh files, in name order.\n"
    "  --parts-sep SEP    file names up to SEP name the building (Sionna RT scenes: -itu_)\n"
    "  --exclude NAME     leave out files of that name (repeatable; say ground.ply for a Sionna scene)\n"
    "  --bottom Z         extend each building's open bottom down to Z first, along its walls (below the terrain)\n"
    "  --repair-alpha A   a building whose parts intersect, or that stays open, is replaced by its 3D alpha wrap,\n"
    "                     which enters no gap narrower than A (3.0 m; 0: no repair)\n"
    "  --repair-offset D  the wrap lies D outside the building's faces (0.05 m)\n"
    "  --skip-invalid     leave out buildings that still do not make a valid solid, naming them (default: an error)\n"
    "  --touch-gap G      solids touching along an edge or at a corner only are set apart by G each (0.001)\n"
    "  --objects FILE     also write a CSV of object, building name (the faces' object)\n"
    "  -o OUT             output mesh (checked before it is written)\n"
    "  -q, --quiet        only errors on stderr\n"
    "  -h, --help         this text\n"
    "Exit status: 0 done, 1 the union is not valid (run tbld-check), 2 bad usage or input, 3 an internal failure.\n";

typedef struct {
  char **v;
  size_t n, cap;
} names;

static int push(names *s, const char *p) {
  if (s->n == s->cap) {
    size_t cap = s->cap ? 2 * s->cap : 64;
    char **v = realloc(s->v, cap * sizeof *v);
    if (!v) return 0;
    s->v = v, s->cap = cap;
  }
  return (s->v[s->n] = strdup(p)) ? (s->n++, 1) : 0;
}

/* Frees the names of a and b; returns status (an early exit while parsing the options). */
static int names_free(names *a, names *b, int status) {
  for (size_t k = 0; k < a->n; k++) free(a->v[k]);
  for (size_t k = 0; k < b->n; k++) free(b->v[k]);
  free(a->v), free(b->v);
  return status;
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static int is_mesh(const char *name) {
  const char *dot = strrchr(name, '.');
  return dot && (!strcmp(dot, ".ply") || !strcmp(dot, ".obj") || !strcmp(dot, ".off") || !strcmp(dot, ".stl"));
}

/* The files of a directory argument, sorted; a file argument as it is. */
static int expand(const char *arg, names *files, const names *exclude) {
  DIR *d = opendir(arg);
  if (!d) return push(files, arg) ? 0 : -1;
  names here = {NULL, 0, 0};
  struct dirent *e;
  int ok = 1;
  while (ok && (e = readdir(d))) {
    if (!is_mesh(e->d_name)) continue;
    int skip = 0;
    for (size_t k = 0; k < exclude->n; k++) skip |= !strcmp(e->d_name, exclude->v[k]);
    if (skip) continue;
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", arg, e->d_name);
    ok = push(&here, path);
  }
  closedir(d);
  if (here.n) qsort(here.v, here.n, sizeof *here.v, cmp_str);
  for (size_t k = 0; k < here.n; k++) ok = ok && push(files, here.v[k]), free(here.v[k]);
  free(here.v);
  return ok ? 0 : -1;
}

/* The part name after sep in a file's base name (up to the extension; "" without sep). */
static void part_of(const char *path, const char *sep, char *out, size_t n) {
  const char *base = strrchr(path, '/'), *at = NULL;
  base = base ? base + 1 : path;
  at = sep ? strstr(base, sep) : NULL;
  snprintf(out, n, "%s", at ? at + strlen(sep) : "");
  char *dot = strrchr(out, '.');
  if (dot) *dot = '\0';
}

/* A part's material from its file name (Sionna RT: NAME-itu_MATERIAL.ply): the part name when it is an ITU
 * name, NONE when it is not and sep is no Sionna separator; -1 (said) when a Sionna part names no material. */
static int part_material(const cli *c, const char *path, const char *sep) {
  char part[1024];
  part_of(path, sep, part, sizeof part);
  int m = tbld_material_from_name(part);
  size_t ns = sep ? strlen(sep) : 0;
  if (m < 0 && part[0] && ns >= 4 && !strcmp(sep + ns - 4, "itu_")) {
    cli_fail(c, "%s: '%s' is no ITU radio material (one of %s)", path, part, cli_material_names());
    return -1;
  }
  return m < 0 ? TBLD_MATERIAL_NONE : m;
}

/* The mesh of a part file with its material (checked before), or NULL with *rc set. */
static tbld_mesh *read_part(const cli *c, const char *path, const char *sep, int *rc) {
  int mat = part_material(c, path, sep);
  tbld_mesh *m = NULL, *t = NULL;
  if ((*rc = tbld_mesh_read(c->ctx, path, NULL, &m)) != TBLD_OK || mat == TBLD_MATERIAL_NONE) return m;
  size_t nt = tbld_mesh_num_triangles(c->ctx, m);
  uint8_t *mats = malloc(nt ? nt : 1);
  if (!mats) *rc = TBLD_ENOMEM;
  else memset(mats, mat, nt), *rc = tbld_mesh_with_materials(c->ctx, m, mats, &t);
  free(mats), tbld_mesh_free(m);
  return t;
}

/* The building a file belongs to: its base name, cut at sep (or at the extension). */
static void building_of(const char *path, const char *sep, char *out, size_t n) {
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  snprintf(out, n, "%s", base);
  char *cut = sep ? strstr(out, sep) : NULL;
  if (!cut) cut = strrchr(out, '.');
  if (cut) *cut = '\0';
}

int main(int argc, char **argv) {
  argv = cli_args(&argc, argv);
  const char *outp = NULL, *sep = NULL, *objects = NULL;
  names args = {NULL, 0, 0}, exclude = {NULL, 0, 0}, files = {NULL, 0, 0};
  int quiet = 0, status = CLI_BAD_INPUT;
  tbld_solid_options so = TBLD_SOLID_OPTIONS_INIT;
  tbld_union_options uo = TBLD_UNION_OPTIONS_INIT;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (cli_help_or_version(a, "tbld-solids", usage)) {
      return names_free(&args, &exclude, CLI_OK);
    } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) quiet = 1;
    else if (!strcmp(a, "--skip-invalid")) uo.skip_invalid = 1;
    else if (!strcmp(a, "-o") || !strcmp(a, "--parts-sep") || !strcmp(a, "--exclude") || !strcmp(a, "--bottom") ||
             !strcmp(a, "--touch-gap") || !strcmp(a, "--objects") || !strcmp(a, "--repair-alpha") ||
             !strcmp(a, "--repair-offset")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "tbld-solids: %s needs a value\n", a);
        return names_free(&args, &exclude, CLI_BAD_INPUT);
      }
      const char *v = argv[++i];
      if (!strcmp(a, "-o")) outp = v;
      else if (!strcmp(a, "--parts-sep")) sep = v;
      else if (!strcmp(a, "--objects")) objects = v;
      else if (!strcmp(a, "--exclude")) {
        if (!push(&exclude, v)) return names_free(&args, &exclude, CLI_BAD_INPUT);
      } else if (!strcmp(a, "--bottom")) {
        if (!cli_parse_double(v, &so.bottom_z)) {
          fprintf(stderr, "tbld-solids: --bottom wants a number, got '%s'\n", v);
          return names_free(&args, &exclude, CLI_BAD_INPUT);
        }
        so.extend_bottom = 1;
      } else if (!strcmp(a, "--repair-alpha") || !strcmp(a, "--repair-offset")) {
        double *d = a[9] == 'a' ? &uo.repair_alpha : &uo.repair_offset;
        if (!cli_parse_double(v, d) || !(*d >= 0) || (*d == 0 && a[9] == 'o')) {
          fprintf(stderr, "tbld-solids: %s wants a %s distance, got '%s'\n", a, a[9] == 'a' ? "non-negative" : "positive", v);
          return names_free(&args, &exclude, CLI_BAD_INPUT);
        }
      } else if (!cli_parse_double(v, &uo.touch_gap) || uo.touch_gap <= 0) {
        fprintf(stderr, "tbld-solids: --touch-gap wants a positive number, got '%s'\n", v);
        return names_free(&args, &exclude, CLI_BAD_INPUT);
      }
    } else if (a[0] == '-' && a[1]) {
      fprintf(stderr, "tbld-solids: unknown option '%s' (see --help)\n", a);
      return names_free(&args, &exclude, CLI_BAD_INPUT);
    } else if (!push(&args, a)) return names_free(&args, &exclude, CLI_BAD_INPUT);
  }
  if (!args.n || !outp) {
    fputs(usage, stderr);
    return names_free(&args, &exclude, CLI_BAD_INPUT);
  }
  if (!cli_output_format_ok("tbld-solids", outp) || cli_same_output("tbld-solids", outp, "-o", objects, "--objects"))
    return names_free(&args, &exclude, CLI_BAD_INPUT);
  cli c;
  if (cli_init(&c, "tbld-solids", quiet) != CLI_OK) return names_free(&args, &exclude, CLI_INTERNAL);
  for (size_t k = 0; k < args.n; k++)
    if (expand(args.v[k], &files, &exclude) != 0) {
      cli_fail(&c, "out of memory listing %s", args.v[k]);
      goto done;
    }
  for (size_t k = 0; k < files.n; k++) /* a Sionna part that names no material is bad input, said before reading */
    if (part_material(&c, files.v[k], sep) < 0) goto done;
  /* one solid per building: its files appended, made a solid, its faces' object its number */
  names built = {NULL, 0, 0};
  tbld_mesh *all = NULL, *u = NULL;
  size_t bad = 0;
  int rc = TBLD_OK;
  double t0 = cli_now();
  cli_bar_begin(&c, "reading solids");
  for (size_t i = 0; i < files.n && rc == TBLD_OK;) {
    cli_bar(&c, (double)i / (double)files.n);
    char key[1024], other[1024];
    building_of(files.v[i], sep, key, sizeof key);
    tbld_mesh *parts = NULL;
    size_t j = i;
    for (; j < files.n && rc == TBLD_OK; j++) {
      building_of(files.v[j], sep, other, sizeof other);
      if (strcmp(key, other)) break;
      tbld_mesh *t = NULL, *m = read_part(&c, files.v[j], sep, &rc);
      if (rc == TBLD_OK) rc = tbld_mesh_append(c.ctx, parts ? parts : m, parts ? m : NULL, 0, &t);
      tbld_mesh_free(parts), tbld_mesh_free(m);
      parts = t;
    }
    i = j;
    tbld_mesh *s = NULL, *t = NULL;
    so.name = key; /* the warnings name the building */
    if (rc == TBLD_OK) rc = tbld_solid_from_mesh(c.ctx, parts, &so, &s, NULL);
    if (rc != TBLD_OK && uo.skip_invalid && rc != TBLD_ENOMEM && rc != TBLD_EIO) {
      cli_info(&c, "warning: building %s left out: %s", key, tbld_context_errmsg(c.ctx));
      rc = TBLD_OK, bad++;
    } else if (rc == TBLD_OK) {
      int32_t *obj = (int32_t *)tbld_mesh_objects(c.ctx, s);
      for (size_t f = 0; f < tbld_mesh_num_triangles(c.ctx, s); f++) obj[f] = (int32_t)built.n;
      if (!push(&built, key)) rc = TBLD_ENOMEM;
      else rc = tbld_mesh_append(c.ctx, all ? all : s, all ? s : NULL, 0, &t);
      tbld_mesh_free(all);
      all = t;
    }
    tbld_mesh_free(parts), tbld_mesh_free(s);
  }
  cli_bar_end(&c, rc == TBLD_OK);
  double t1 = cli_now();
  tbld_union_report rep = TBLD_UNION_REPORT_INIT;
  if (rc == TBLD_OK && !all) {
    cli_fail(&c, "no building mesh among the inputs");
    goto free_all;
  }
  uo.object_names = (const char *const *)built.v, uo.num_object_names = built.n;
  if (rc == TBLD_OK) rc = tbld_solids_union(c.ctx, all, &uo, &u, &rep);
  double t2 = cli_now();
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  if (rc == TBLD_OK) rc = tbld_mesh_check(c.ctx, u, NULL, &r);
  if (rc == TBLD_OK) rc = cli_write(&c, u, outp, NULL, NULL);
  if (rc != TBLD_OK) {
    status = cli_fail_ctx(&c);
    goto free_all;
  }
  if (objects) {
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp", objects);
    FILE *f = fopen(tmp, "w");
    int werr = !f;
    if (f) {
      werr |= fprintf(f, "object,building\n") < 0;
      for (size_t k = 0; k < built.n; k++) werr |= fprintf(f, "%zu,\"%s\"\n", k, built.v[k]) < 0;
      werr |= fclose(f) != 0;
    }
    if (werr || rename(tmp, objects) != 0) {
      remove(tmp);
      status = cli_fail(&c, "%s: cannot write the object table", objects);
      goto free_all;
    }
  }
  cli_info(&c, "%zu files, %zu buildings (%zu left out) -> %zu solids (%zu unfit repaired, %zu left out, %zu in %zu overlapping "
           "groups, %zu of them grown 1 touch gap to overlap clearly, %zu left out), %zu vertex copies where solids only touch -> %zu pieces, %zu triangles, %s "
           "-> %s (solids %.2f s, union %.2f s)", files.n, built.n + bad, bad, rep.solids, rep.repaired, rep.left_out, rep.joined,
           rep.groups, rep.grown, rep.not_joined, rep.separated, rep.pieces, tbld_mesh_num_triangles(c.ctx, u),
           r.valid && r.closed ? "valid, closed" : "NOT valid", outp, t1 - t0, t2 - t1);
  status = CLI_OK;
  if (!r.valid || !r.closed) status = CLI_FAILED_CHECK, cli_fail(&c, "the union is not a valid closed shell (run tbld-check)");
free_all:
  tbld_mesh_free(all), tbld_mesh_free(u);
  for (size_t k = 0; k < built.n; k++) free(built.v[k]);
  free(built.v);
done:
  for (size_t k = 0; k < files.n; k++) free(files.v[k]);
  for (size_t k = 0; k < args.n; k++) free(args.v[k]);
  for (size_t k = 0; k < exclude.n; k++) free(exclude.v[k]);
  free(files.v), free(args.v), free(exclude.v);
  cli_done(&c);
  return status;
}
