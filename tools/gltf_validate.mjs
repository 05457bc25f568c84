#!/usr/bin/env node
// Validates glTF files with the Khronos glTF validator (npm package gltf-validator, installed by
// `tools/dev setup` into tools/node/node_modules). Exit 0: no errors and no warnings in any file;
// 1: a file has errors or warnings (the report is printed); 77: the validator is not installed and
// CI is not set (ctest SKIP_RETURN_CODE); under CI a missing validator is a failure (exit 1).
// With --expect-invalid the sense is reversed (exit 0 only when every file has errors), so a test
// shows the check can fail.
//   node tools/gltf_validate.mjs [--expect-invalid] FILE.gltf...
import { readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import path from "node:path";
import { fileURLToPath } from "node:url";

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, "node", "package.json"));
let validator;
try {
  validator = require("gltf-validator");
} catch (e) {
  const ci = process.env.CI && process.env.CI !== "0" && process.env.CI !== "false";
  console.error(`gltf_validate: gltf-validator is not installed in ${path.join(here, "node")} ` +
                `(run tools/dev setup): ${e.message}`);
  process.exit(ci ? 1 : 77);
}

const expectInvalid = process.argv[2] === "--expect-invalid";
const files = process.argv.slice(expectInvalid ? 3 : 2);
if (files.length === 0) {
  console.error("usage: node tools/gltf_validate.mjs FILE.gltf...");
  process.exit(2);
}
let bad = 0;
for (const file of files) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: file,
    // External buffers and images resolve next to the glTF, as a loader would.
    externalResourceFunction: (uri) =>
      readFile(path.join(path.dirname(file), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const { numErrors, numWarnings, numInfos } = report.issues;
  console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos ` +
              `(validator ${report.validatorVersion})`);
  if (expectInvalid) {
    if (numErrors === 0) bad++;
  } else if (numErrors > 0 || numWarnings > 0) {
    bad++;
  }
  for (const m of report.issues.messages)
    if (m.severity <= 1) console.log(`  ${m.code} ${m.pointer ?? ""}: ${m.message}`);
}
process.exit(bad ? 1 : 0);
