// Validates a .gltf or .glb with the Khronos glTF-Validator (the npm package
// gltf-validator), external buffers and images read from the model's folder.
//
//   node tests/tools/gltf_validate.mjs MODEL.gltf|MODEL.glb [--validator DIR] [--verbose]
//
// DIR is the package's folder (node_modules/gltf-validator), else the
// GLTF_VALIDATOR environment variable, else the package resolved by node.
// Prints one line "errors: E warnings: W infos: I hints: H" (with --verbose,
// every message of severity error or warning first, one a line) and exits 0
// when there are no errors, 1 when there are, 2 on a usage or load failure.
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const args = process.argv.slice(2);
let model = null;
let validatorDir = process.env.GLTF_VALIDATOR || null;
let verbose = false;
for (let i = 0; i < args.length; ++i) {
    if (args[i] === '--validator') validatorDir = args[++i];
    else if (args[i] === '--verbose') verbose = true;
    else if (model === null) model = args[i];
    else {
        console.error(`gltf_validate: unexpected argument ${args[i]}`);
        process.exit(2);
    }
}
if (model === null || validatorDir === undefined) {
    console.error('usage: gltf_validate.mjs MODEL.gltf|MODEL.glb [--validator DIR] [--verbose]');
    process.exit(2);
}

const require = createRequire(import.meta.url);
let validator;
try {
    validator = require(validatorDir ? path.resolve(validatorDir) : 'gltf-validator');
} catch (e) {
    console.error(`gltf_validate: cannot load the gltf-validator package: ${e.message}`);
    process.exit(2);
}

const folder = path.dirname(path.resolve(model));
const severities = ['error', 'warning', 'info', 'hint'];
try {
    const bytes = new Uint8Array(fs.readFileSync(model));
    const report = await validator.validateBytes(bytes, {
        uri: path.basename(model),
        maxIssues: 0,
        writeTimestamp: false,
        externalResourceFunction: (uri) =>
            fs.promises.readFile(path.resolve(folder, decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
    });
    const issues = report.issues;
    if (verbose)
        for (const m of issues.messages)
            if (m.severity <= 1) console.log(`${severities[m.severity]}: ${m.code}: ${m.pointer || ''}: ${m.message}`);
    console.log(`errors: ${issues.numErrors} warnings: ${issues.numWarnings} infos: ${issues.numInfos} hints: ${issues.numHints}`);
    process.exit(issues.numErrors > 0 ? 1 : 0);
} catch (e) {
    console.error(`gltf_validate: ${model}: ${e}`);
    process.exit(2);
}
