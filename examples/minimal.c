/* The smallest useful libterrabld program: build a mesh, check it, print the report, optionally write it.
 * Also the program the install test compiles against the installed headers and library. */
#include <stdio.h>
#include <string.h>
#include <terrabld.h>

static const char usage[] =
    "usage: tbld-minimal [OUT]\n"
    "Builds a tetrahedron, checks it, prints the JSON report and writes the mesh to OUT (.ply, .obj, .off, .stl,\n"
    ".wrl) when given: the smallest libterrabld program (examples/minimal.c).\n"
    "  --version          the version\n"
    "  -h, --help         this text\n"
    "Exit status: 0 valid and closed, 1 not, 2 bad usage.\n";

int main(int argc, char **argv) {
  const char *out = NULL;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) return fputs(usage, stdout) < 0;
    if (!strcmp(argv[i], "--version")) return printf("tbld-minimal (libterrabld) %s\n", tbld_version_string()) < 0;
    if (!strcmp(argv[i], "--") && i + 1 < argc) {
      out = argv[++i];
      break;
    }
    if (argv[i][0] == '-' || out) {
      fprintf(stderr, "tbld-minimal: %s '%.*s' (see --help)\n", argv[i][0] == '-' ? "unknown option" : "unexpected",
              (int)strcspn(argv[i], "="), argv[i]);
      return 2;
    }
    out = argv[i];
  }
  if (tbld_version_number() != TBLD_VERSION_NUMBER) {
    fprintf(stderr, "headers %s but library %s\n", TBLD_VERSION_STRING, tbld_version_string());
    return 1;
  }
  tbld_context *ctx = NULL;
  if (tbld_context_new(&ctx) != TBLD_OK) return 1;
  /* a tetrahedron with outward normals */
  const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const uint32_t tri[] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};
  tbld_mesh *mesh = NULL;
  tbld_check_report rep = TBLD_CHECK_REPORT_INIT;
  char *json = NULL;
  int rc = tbld_mesh_new(ctx, xyz, 4, tri, 4, NULL, NULL, &mesh);
  if (rc == TBLD_OK) rc = tbld_mesh_check(ctx, mesh, NULL, &rep);
  if (rc == TBLD_OK) rc = tbld_check_report_json(ctx, &rep, &json);
  if (rc == TBLD_OK && out) rc = tbld_mesh_write(ctx, mesh, out, NULL);
  if (rc != TBLD_OK) fprintf(stderr, "error: %s\n", tbld_context_errmsg(ctx));
  else printf("libterrabld %s: %s\n", tbld_version_string(), json);
  tbld_free(json);
  tbld_mesh_free(mesh);
  tbld_context_free(ctx);
  return rc == TBLD_OK && rep.valid && rep.closed ? 0 : 1;
}
