// ESLint's flat config for the repository's JavaScript, run from the repository root by ctest
// style.eslint (`node tools/lint/node_modules/eslint/bin/eslint.js --config tools/lint/eslint.config.js
// --max-warnings 0 .`; packages: bash scripts/npm-ci.sh tools/lint). eslint:recommended plus rules
// that catch defects rather than taste; the layout is .clang-format's (style.line_length).
import js from "@eslint/js";
import globals from "globals";

const defects = {
  "no-unused-vars": ["error", { ignoreRestSiblings: true }],
  eqeqeq: ["error", "always", { null: "ignore" }],
  "array-callback-return": "error",
  "no-self-compare": "error",
  "no-template-curly-in-string": "error",
  "no-unreachable-loop": "error",
  "no-duplicate-imports": "error",
  "no-eval": "error",
  "no-implied-eval": "error",
  "no-new-func": "error",
  "no-throw-literal": "error",
};

export default [
  { ignores: ["**/node_modules/", "build/", "out/"] },
  { files: ["**/*.js", "**/*.mjs"], ...js.configs.recommended },
  {
    files: ["**/*.js", "**/*.mjs"],
    languageOptions: { ecmaVersion: 2022, sourceType: "module" },
    linterOptions: { reportUnusedDisableDirectives: "error" },
    rules: defects,
  },
  // The dashboard: ES modules in the browser.
  { files: ["web/**/*.js"], languageOptions: { globals: globals.browser } },
  // The node tests and tools, and this file. The browser tests' page.evaluate() callbacks run in
  // the page, so tests/web/ also knows the browser's names.
  { files: ["tests/**/*.js", "tests/**/*.mjs", "tools/**/*.js"], languageOptions: { globals: globals.node } },
  { files: ["tests/web/**/*.js", "tests/web/**/*.mjs"], languageOptions: { globals: globals.browser } },
];
