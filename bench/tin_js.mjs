// The JS anchors of bench_terrain, timed in-process like hmm_bench: martini (@mapbox/martini: createTile +
// getMesh, a 2^k+1 grid) or delatin (new Delatin + run), on a raw float32 grid (row-major, metres).
// Usage: node tin_js.mjs martini|delatin NODE_MODULES GRID.f32 W H REPS ERR...
// Prints "<tool> lib err E: P points, T triangles, ms median M min A max B (REPS reps)" per error, as hmm_bench.
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { pathToFileURL } from "node:url";

const [tool, modules, grid, w, h, reps, ...errs] = process.argv.slice(2);
const W = Number(w), H = Number(h), R = Number(reps);
if (!["martini", "delatin"].includes(tool) || !errs.length || !(W > 1) || !(H > 1) || !(R > 0)) {
  console.error("usage: node tin_js.mjs martini|delatin NODE_MODULES GRID.f32 W H REPS ERR...");
  process.exit(2);
}
const buf = readFileSync(grid);
if (buf.length !== 4 * W * H) {
  console.error(`${grid}: ${buf.length} bytes, want ${4 * W * H}`);
  process.exit(2);
}
const z = new Float32Array(buf.buffer, buf.byteOffset, W * H);
const entry = tool === "martini" ? "@mapbox/martini/index.js" : "delatin/index.js";
const mod = (await import(pathToFileURL(join(modules, entry)).href)).default;
if (tool === "martini" && (W !== H || ((W - 1) & (W - 2)) !== 0)) {
  console.error(`martini wants a (2^k+1) x (2^k+1) grid, not ${W} x ${H}`);
  process.exit(2);
}

// One call: points and triangles of the TIN within err.
function once(err) {
  if (tool === "martini") {
    const mesh = new mod(W).createTile(z).getMesh(err);
    return [mesh.vertices.length / 2, mesh.triangles.length / 3];
  }
  const tin = new mod(z, W, H);
  tin.run(err);
  return [tin.coords.length / 2, tin.triangles.length / 3];
}

for (const e of errs.map(Number)) {
  const t = [];
  let np = 0, nt = 0;
  for (let r = 0; r < R + 1; r++) { // the first call untimed (the JIT warms up)
    const t0 = process.hrtime.bigint();
    [np, nt] = once(e);
    const ms = Number(process.hrtime.bigint() - t0) / 1e6;
    if (r) t.push(ms);
  }
  t.sort((a, b) => a - b);
  console.log(`${tool} lib err ${e}: ${np} points, ${nt} triangles, ms median ${t[t.length >> 1].toFixed(2)} ` +
              `min ${t[0].toFixed(2)} max ${t[t.length - 1].toFixed(2)} (${R} reps)`);
}
