// Renders every LaTeX fragment of a JSON list [{label, latex, display}] with
// KaTeX in strict mode, throwing on any error; prints each failure and exits
// 1 if there was one. Run by tests/katex.rs (cargo test --features katex),
// with KaTeX installed by .ci/run (npm install --prefix target/katex katex).
const fs = require("fs");
const katex = require("katex");

const items = JSON.parse(fs.readFileSync(process.argv[2], "utf8"));
let failed = 0;
for (const item of items) {
  try {
    katex.renderToString(item.latex, {
      displayMode: item.display,
      strict: "error",
      throwOnError: true,
    });
  } catch (e) {
    failed += 1;
    console.log(`${item.label}: ${e.message}\n    ${item.latex}`);
  }
}
console.log(`${items.length - failed} of ${items.length} fragments render`);
process.exit(failed ? 1 : 0);
