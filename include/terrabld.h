/* libterrabld umbrella header: include this one. See docs/guide.md and docs/api.md. */
#ifndef TERRABLD_H
#define TERRABLD_H

#include "terrabld/common.h"
#include "terrabld/version.h"
#include "terrabld/errors.h"
#include "terrabld/context.h"
#include "terrabld/mesh.h"
#include "terrabld/check.h"
#include "terrabld/io.h"
#include "terrabld/grid.h"
#include "terrabld/terrain.h"
#include "terrabld/contours.h"
#include "terrabld/buildings.h"
#include "terrabld/ustar.h"
#include "terrabld/simplify.h"
#include "terrabld/tiles.h"

#endif /* TERRABLD_H */
