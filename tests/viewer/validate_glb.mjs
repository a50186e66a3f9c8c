// node validate_glb.mjs A.glb [B.glb ...]: the Khronos glTF validator (npm gltf-validator) on each GLB;
// prints one JSON line: [{file, numErrors, numWarnings, numInfos, numHints, messages: [{code, severity, pointer, message}]}]
// (severity: 0 error, 1 warning, 2 info, 3 hint). Exit 1 only when a file cannot be read or parsed at all.
import fs from "node:fs";
import validator from "gltf-validator";

const out = [];
for (const file of process.argv.slice(2)) {
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
    uri: file, format: "glb", maxIssues: 0, writeTimestamp: false,
  });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  out.push({ file, numErrors, numWarnings, numInfos, numHints,
             messages: messages.map(({ code, severity, pointer, message }) => ({ code, severity, pointer, message })) });
}
console.log(JSON.stringify(out));
