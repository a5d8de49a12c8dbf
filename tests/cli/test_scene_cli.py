"""The ray-tracer hand-off from the drivers: the Sionna RT / Mitsuba 3 scene of the demo and of Munich's
buildings on a terrain, checked by xmllint and by reading every file back independently of the library."""
import json
import math
import os
import re
import shutil
import subprocess
import unittest
import xml.etree.ElementTree as ET

import plyfile
import pngfile
from test_buildings_cli import TMP, run
from test_solids_cli import BUNDLED, MUNICH, block, on_terrain, write_bumps

ITU = {"concrete", "brick", "plasterboard", "wood", "glass", "ceiling_board", "chipboard", "plywood", "marble",
       "floorboard", "metal", "very_dry_ground", "medium_dry_ground", "wet_ground"}


def read_scene(test, xml_path):
    """(origin, shapes) of a scene the library wrote: each shape (id, material, vertices, faces) read from its
    PLY, which must be float32; xmllint must accept the XML."""
    p = subprocess.run(["xmllint", "--noout", xml_path], capture_output=True, text=True)
    test.assertEqual(p.returncode, 0, p.stderr)
    root = ET.parse(xml_path).getroot()
    test.assertEqual(root.tag, "scene")
    bsdfs = {b.get("id"): b for b in root.findall("bsdf")}
    for name, b in bsdfs.items():
        test.assertEqual(b.get("type"), "itu-radio-material")
        test.assertIn(b.find("string").get("value"), ITU)
        test.assertEqual(b.find("string").get("value"), name)
    with open(xml_path[:-4] + ".json") as f:
        side = json.load(f)
    shapes = []
    for s in root.findall("shape"):
        fn = s.find("string").get("value")
        path = os.path.join(os.path.dirname(xml_path), fn)
        test.assertTrue(os.path.isfile(path), fn)
        with open(path, "rb") as f:
            head = f.read(400)
        test.assertIn(b"property float x", head)
        ref = s.find("ref").get("id")
        test.assertIn(ref, bsdfs)
        verts, faces = plyfile.read(path)
        shapes.append((s.get("id"), ref, verts, [f["vertex_indices"] for f in faces]))
    test.assertEqual([x["id"] for x in side["shapes"]], [x[0] for x in shapes])
    return side["origin"], shapes, side


class DemoScene(unittest.TestCase):
    def test_demo_sionna_scene(self):
        """tbld-scene --demo --sionna: xmllint accepts the XML, every file it names is a float32 PLY, the shapes'
        faces add up to the mesh's, every material is an ITU name, and each shape's face is the mesh's face of
        that material (in order) within 1 mm once the recorded origin is added."""
        out, sdir = os.path.join(TMP, "sc_demo.ply"), os.path.join(TMP, "sc_demo_scene")
        shutil.rmtree(sdir, ignore_errors=True)
        rc, _, err = run("tbld-scene", "--demo", "-q", "-o", out, "--sionna", sdir)
        self.assertEqual(rc, 0, err)
        origin, shapes, side = read_scene(self, os.path.join(sdir, "scene.xml"))
        self.assertIn("UTM zone 34S", side["crs"])
        verts, faces = plyfile.read(out)
        by_material = {}
        for f in faces:
            by_material.setdefault(f["material"], []).append(f["vertex_indices"])
        self.assertEqual(sum(len(s[3]) for s in shapes), len(faces))
        self.assertEqual({s[1] for s in shapes}, {"medium_dry_ground", "concrete", "metal"})
        worst = 0.0
        for sid, mat, sv, sf in shapes:
            code = [k for k in range(1, 15) if plyfile_material_name(k) == mat][0]
            theirs = by_material[code]
            self.assertEqual(len(theirs), len(sf), sid)
            for a, b in zip(sf, theirs):
                for i, j in zip(a, b):
                    d = math.dist([sv[i][k] + origin[k] for k in range(3)], verts[j])
                    worst = max(worst, d)
        self.assertLess(worst, 1e-3)


def footprint_file(path, walls):
    """A GeoJSON of 10 x 10 m footprints in a row, 20 m apart, one per wall material value (None: no attribute);
    every roof 'roof_tiles'."""
    feats = []
    for k, w in enumerate(walls):
        x = 500000 + 20 * k
        props = {"id": "b%d" % k, "height": 8 + k, "roof:material": "roof_tiles"}
        if w is not None:
            props["building:material"] = w
        feats.append({"type": "Feature", "properties": props, "geometry": {"type": "Polygon", "coordinates": [
            [[x, 6000000], [x + 10, 6000000], [x + 10, 6000010], [x, 6000010], [x, 6000000]]]}})
    with open(path, "w") as f:
        json.dump({"type": "FeatureCollection", "features": feats}, f)


class FootprintMaterials(unittest.TestCase):
    def test_materials_from_attributes(self):
        """--material-attr / --roof-material-attr: the walls take each footprint's building:material (ITU names,
        the built-in OSM values, a table file's), the roofs roof:material (roof_tiles: brick), the bases the walls';
        an unknown value is bad input naming the footprint, the value and the ITU names; --skip-invalid warns."""
        fp, out, table = (os.path.join(TMP, "sc_fm" + x) for x in (".geojson", ".ply", ".txt"))
        footprint_file(fp, ["brick", "Stone", None, "adobe"])
        args = ["tbld-buildings", "--footprints", fp, "--footprints-crs", "EPSG:32633", "--flat-ground", "0",
                "--material-attr", "building:material", "--roof-material-attr", "roof:material", "-o", out]
        rc, _, err = run(*args)
        self.assertEqual(rc, 2, err)
        self.assertIn("footprint 'b3': building:material 'adobe' is no radio material", err)
        self.assertIn("concrete, brick, plasterboard", err)
        with open(table, "w") as f:
            f.write("# our survey's names\nadobe = brick\nstone,concrete\n")
        rc, _, err = run(*args, "--material-map", table)
        self.assertEqual(rc, 0, err)
        want = {0: "brick", 1: "concrete", 2: "concrete", 3: "brick"}  # the table's stone, none: the default
        faces = plyfile.read(out)[1]
        for f in faces:
            name = plyfile_material_name(f["material"])
            if f["label"] == 3:
                self.assertEqual(name, "brick", f)  # roof_tiles
            else:
                self.assertEqual(name, want[f["object"]], f)
        rc, _, err = run(*args[:-2], "--skip-invalid", "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertIn("'adobe' is no radio material", err)
        walls = {f["object"]: plyfile_material_name(f["material"]) for f in plyfile.read(out)[1] if f["label"] == 2}
        self.assertEqual(walls, {0: "brick", 1: "marble", 2: "concrete", 3: "concrete"})  # built-in stone: marble
        with open(table, "w") as f:
            f.write("adobe mud\n")
        rc, _, err = run(*args, "--material-map", table)
        self.assertEqual(rc, 2, err)
        self.assertIn("line 1: 'mud' is no ITU radio material", err)


class DemoEdges(unittest.TestCase):
    def test_demo_edges(self):
        """tbld-scene --edges: as many CSV rows as the summary says, every wedge off flat by more than 10 degrees,
        eaves of 270 degrees between roofs and walls, and the same edges as JSON."""
        out, csv, js = (os.path.join(TMP, "sc_edges" + x) for x in (".ply", ".csv", ".json"))
        rc, _, err = run("tbld-scene", "--demo", "-o", out, "--edges", csv)
        self.assertEqual(rc, 0, err)
        n = int(re.search(r"edges +(\d+) diffraction edges written", err).group(1))
        with open(csv) as f:
            rows = list(__import__("csv").DictReader(f))
        self.assertEqual(len(rows), n)
        self.assertTrue(all(abs(float(r["wedge_deg"]) - 180) > 10 for r in rows))
        eaves = [r for r in rows if {r["label0"], r["label1"]} == {"roof", "wall"}]
        self.assertGreater(len(eaves), 300)
        self.assertGreater(sum(abs(float(r["wedge_deg"]) - 270) < 1 for r in eaves), len(eaves) / 2)
        self.assertTrue(all(r["material0"] in ITU and r["material1"] in ITU for r in rows))
        rc, _, err = run("tbld-convert", "-q", out, "-o", os.path.join(TMP, "sc_edges_copy.ply"), "--edges", js)
        self.assertEqual(rc, 0, err)
        with open(js) as f:
            self.assertEqual(json.load(f)["count"], n)


class DemoPreview(unittest.TestCase):
    def test_demo_preview_shows_terrain_and_buildings(self):
        """tbld-scene --preview: a 1200 x 800 PNG in which the sky, the terrain (medium_dry_ground green) and the
        buildings (concrete walls, metal roofs: grey and blue-grey, neither green nor sky) each cover a share;
        tbld-preview draws the same shell by label, and refuses a bad size."""
        png = os.path.join(TMP, "sc_preview.png")
        rc, _, err = run("tbld-scene", "--demo", "-q", "--preview", png)
        self.assertEqual(rc, 0, err)
        w, h, rows = pngfile.read(png)
        self.assertEqual((w, h), (1200, 800))
        kinds = {"sky": 0, "terrain": 0, "building": 0}
        for row in rows[::4]:
            for x in range(0, 3 * w, 12):
                r, g, b = row[x], row[x + 1], row[x + 2]
                if b > 230 and g > 210:
                    kinds["sky"] += 1
                elif g > r + 8 and g > b + 20:
                    kinds["terrain"] += 1
                elif b >= g - 5 and abs(r - g) < 40:
                    kinds["building"] += 1
        total = (h // 4) * (w // 4)
        self.assertGreater(kinds["terrain"], 0.3 * total, kinds)
        self.assertGreater(kinds["building"], 0.02 * total, kinds)
        rc, _, err = run("tbld-preview", "-q", png, "-o", png)
        self.assertEqual(rc, 2)  # a PNG is no mesh
        ply = os.path.join(TMP, "sc_preview.ply")
        self.assertEqual(run("tbld-scene", "--demo", "-q", "-o", ply)[0], 0)
        rc, _, err = run("tbld-preview", ply, "-o", png, "--by", "label", "--size", "320x200", "--frame", "all")
        self.assertEqual(rc, 0, err)
        self.assertEqual(pngfile.read(png)[:2], (320, 200))
        rc, _, err = run("tbld-preview", ply, "-o", png, "--size", "10x10")
        self.assertEqual(rc, 2, err)
        self.assertIn("--size 10x10", err)


def gltf_report(test, path):
    """Khronos's glTF-Validator's report on a .glb (node and the npm package that scripts/setup-deps installs)."""
    root = subprocess.run(["npm", "root", "-g"], capture_output=True, text=True).stdout.strip()
    env = dict(os.environ, NODE_PATH=root)
    p = subprocess.run(["node", os.path.join(os.path.dirname(os.path.abspath(__file__)), "gltf_validate.js"), path],
                       capture_output=True, text=True, env=env)
    test.assertEqual(p.returncode, 0, p.stderr)
    return json.loads(p.stdout)


class DemoGltf(unittest.TestCase):
    def test_demo_glb_validates(self):
        """The demo's .glb passes glTF-Validator with no error and no warning, by material (one mesh, a primitive
        per material) and by object (a mesh per building); its triangles are the shell's."""
        glb, ply = os.path.join(TMP, "sc_demo.glb"), os.path.join(TMP, "sc_demo_glb.ply")
        rc, _, err = run("tbld-scene", "--demo", "-q", "-o", ply)
        self.assertEqual(rc, 0, err)
        nfaces = len(plyfile.read(ply)[1])
        for group, meshes in (("material", 1), ("object", None)):
            rc, _, err = run("tbld-convert", "-q", ply, "-o", glb, "--group", group)
            self.assertEqual(rc, 0, err)
            r = gltf_report(self, glb)
            self.assertEqual((r["issues"]["numErrors"], r["issues"]["numWarnings"]), (0, 0), r["issues"]["messages"])
            self.assertEqual(r["info"]["totalTriangleCount"], nfaces)
            self.assertEqual(r["info"]["materialCount"], 3)
            if meshes:
                self.assertEqual(r["info"]["drawCallCount"], 3)
            else:
                self.assertGreater(r["info"]["drawCallCount"], 200)  # a primitive per building and material


def plyfile_material_name(code):
    """The ITU name of a material code, as the PLY header's tbld_materials comment lists them."""
    return ["none", "concrete", "brick", "plasterboard", "wood", "glass", "ceiling_board", "chipboard", "plywood",
            "marble", "floorboard", "metal", "very_dry_ground", "medium_dry_ground", "wet_ground"][code]


@unittest.skipUnless(os.path.isdir(MUNICH), "shared data absent: " + MUNICH)
class MunichScene(unittest.TestCase):
    def test_materials_kept_on_a_terrain(self):
        """Munich's buildings joined on a bumpy terrain keep their marble and metal (from Sionna's file names)
        in the scene, next to the terrain's ground; by object, each building's shapes are its own."""
        solids, src = os.path.join(TMP, "sc_munich.ply"), os.path.join(TMP, "sc_munich_block")
        block(src, -620, -80, -500, 20)
        rc, _, err = run("tbld-solids", "-q", src, "--parts-sep", "-itu_", "--bottom", "-1", "-o", solids)
        self.assertEqual(rc, 0, err)
        asc = os.path.join(TMP, "sc_bumps.asc")
        write_bumps(asc)
        on_terrain(self, asc, solids, "sc_munich")
        xml = os.path.join(TMP, "sc_munich_scene", "munich.xml")
        shutil.rmtree(os.path.dirname(xml), ignore_errors=True)
        os.makedirs(os.path.dirname(xml))
        rc, _, err = run("tbld-convert", "-q", os.path.join(TMP, "sc_munich_scene.ply"), "-o", xml, "--group", "object")
        self.assertEqual(rc, 0, err)
        _, shapes, side = read_scene(self, xml)
        mats = {s[1] for s in shapes}
        self.assertTrue({"marble", "metal", "medium_dry_ground"} <= mats, mats)
        self.assertEqual(len({(x.get("object"), x["material"]) for x in side["shapes"]}), len(shapes))
        self.assertGreater(len({x.get("object") for x in side["shapes"]}), 5)



class BadParts(unittest.TestCase):
    def test_bad_part_material(self):
        """A Sionna part whose name after -itu_ is no ITU material is bad input, naming the file and the names."""
        src = os.path.join(TMP, "sc_bad_parts")
        shutil.rmtree(src, ignore_errors=True)
        os.makedirs(src)
        name = "Frauenkirche-itu_marble.ply"  # bundled in examples/data/munich
        shutil.copy(os.path.join(BUNDLED, name), os.path.join(src, name.replace("marble", "granite")))
        rc, _, err = run("tbld-solids", src, "--parts-sep", "-itu_", "-o", os.path.join(TMP, "sc_bad.ply"))
        self.assertEqual(rc, 2, err)
        self.assertIn("'granite' is no ITU radio material (one of concrete, brick,", err)
        self.assertIn(name.replace("marble", "granite"), err)


if __name__ == "__main__":
    unittest.main()


class TileFlag(unittest.TestCase):
    """tbld-scene --tile: one tile of the demo, its summary's tile line; bad usage refused with exit 2."""

    def test_one_tile_and_refusals(self):
        dem, fp = os.path.join(BUNDLED, "..", "capetown", "3318CD_clip_utm34s.tif"), os.path.join(
            BUNDLED, "..", "capetown", "fp_proj_z-ue.geojson")
        out = os.path.join(TMP, "tb_tile.ply")
        rect = "262926.0224431222,6241111.722476826,264519.97319438844,6242712.519012927"  # 64 x 64 cells
        rc, _, err = run("tbld-scene", "--dem", dem, "--footprints", fp, "--footprints-crs", "EPSG:32734", "--tile",
                         rect, "-o", out)
        self.assertEqual(rc, 0, err)
        self.assertRegex(err, r"tile      262926\.02244312\d*,6241111\.7224768\d*,[0-9.,]+: peak memory [0-9.]+ MB")
        self.assertIn("1 border loop(s): valid", err)
        verts, _ = plyfile.read(out)
        self.assertEqual(max(v[0] for v in verts), 264519.97319438844)  # its east side exactly
        rc, _, err = run("tbld-scene", "--flat-ground", "0", "--footprints", fp, "--tile", rect, "-o", out)
        self.assertEqual(rc, 2)
        self.assertIn("--tile needs --dem", err)
        rc, _, err = run("tbld-scene", "--dem", dem, "--footprints", fp, "--tile", "5,5,1,1", "-o", out)
        self.assertEqual(rc, 2)
        self.assertIn("--tile", err)
