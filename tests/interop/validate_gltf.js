// Validate .glb files with the Khronos glTF validator (npm package gltf-validator).
// Usage: NODE_PATH=<folder with node_modules> node validate_gltf.js FILE.glb...
// Prints one `ok`/`FAIL` line per file with its error/warning/info/hint counts (and every
// message that is an error or a warning); exits 1 if any file has an error or a warning.
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

async function main() {
  let failed = false;
  for (const file of process.argv.slice(2)) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      uri: path.basename(file),
      format: 'glb',
      maxIssues: 0,
    });
    const i = report.issues;
    const ok = i.numErrors === 0 && i.numWarnings === 0;
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${file}: glTF validator: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints`
      + ` (validator ${report.validatorVersion})`);
    for (const m of i.messages) {
      if (m.severity <= 1) {
        console.log(`  ${m.severity === 0 ? 'error' : 'warning'} ${m.code} at ${m.pointer || '-'}: ${m.message}`);
      }
    }
    if (!ok) failed = true;
  }
  process.exit(failed ? 1 : 0);
}

main().catch((e) => { console.error(e); process.exit(2); });
