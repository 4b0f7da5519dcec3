// Validates a glTF/GLB with Khronos glTF-Validator (npm gltf-validator); prints the issue counts as JSON and exits 1 on errors.
// Usage: NODE_PATH=<dir with node_modules> node validate_gltf.js FILE
const fs = require('fs');
const v = require('gltf-validator');
const file = process.argv[2];
v.validateBytes(new Uint8Array(fs.readFileSync(file)), {maxIssues: 50}).then(r => {
  console.log(JSON.stringify({errors: r.issues.numErrors, warnings: r.issues.numWarnings, messages: r.issues.messages.filter(m => m.severity <= 1).slice(0, 10)}));
  process.exit(r.issues.numErrors > 0 ? 1 : 0);
}).catch(e => { console.error(e); process.exit(2); });
