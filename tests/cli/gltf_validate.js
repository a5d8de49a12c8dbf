// Validates a .glb with Khronos's glTF-Validator (npm gltf-validator) and prints its report as JSON.
// Usage: node gltf_validate.js FILE.glb   (NODE_PATH must reach the global node_modules)
const fs = require("fs");
const validator = require("gltf-validator");
const data = new Uint8Array(fs.readFileSync(process.argv[2]));
validator.validateBytes(data, {maxIssues: 100}).then(
  (report) => { console.log(JSON.stringify(report)); process.exit(0); },
  (error) => { console.error(String(error)); process.exit(2); });
