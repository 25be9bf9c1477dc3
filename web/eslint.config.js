// ESLint for the dashboard: typescript-eslint's type-aware rules over src/ (tests included) and the
// config files. `npm run lint` allows no warning. Formatting is Prettier's (.prettierrc.json), not ESLint's.
import js from '@eslint/js';
import { defineConfig } from 'eslint/config';
import globals from 'globals';
import tseslint from 'typescript-eslint';

// camelCase code, PascalCase types, UPPER_CASE constants allowed. Data properties (of objects and
// types) may keep the console's JSON spelling, snake_case with units (pos_ned_m, speed_m_s,
// docs/api.md): they are the API, not style, and the dashboard's own value shapes derived from them
// (Track.t_s, GaugeModel.max_m_s) read the same. Methods and function-valued properties are code:
// camelCase. Units in camelCase names: tMs, durationS, altM, yawDeg, speedMps (m/s), yawRateDps (deg/s).
const naming = [
  'error',
  { selector: 'default', format: ['camelCase'], leadingUnderscore: 'allow' },
  { selector: 'import', format: ['camelCase', 'PascalCase'] },
  { selector: 'typeLike', format: ['PascalCase'] },
  { selector: 'enumMember', format: ['PascalCase', 'UPPER_CASE'] },
  { selector: 'variable', modifiers: ['const'], format: ['camelCase', 'UPPER_CASE'] },
  { selector: 'classProperty', modifiers: ['static', 'readonly'], format: ['camelCase', 'UPPER_CASE'] },
  { selector: ['objectLiteralProperty', 'typeProperty'], format: ['camelCase', 'snake_case'] },
  { selector: ['objectLiteralProperty', 'typeProperty'], types: ['function'], format: ['camelCase'] },
  // quoted keys: DOM attributes ('data-testid', 'aria-label'), dotted series names, HTTP headers
  { selector: ['objectLiteralProperty', 'typeProperty'], modifiers: ['requiresQuotes'], format: null },
  // HTTP request headers are spelt as HTTP spells them
  {
    selector: 'objectLiteralProperty',
    filter: { regex: '^(Accept|Authorization)$', match: true },
    format: null,
  },
];

export default defineConfig(
  { ignores: ['dist/', 'node_modules/', 'src/generated/'] },
  js.configs.recommended,
  tseslint.configs.recommendedTypeChecked,
  {
    languageOptions: {
      parserOptions: {
        // src/ through tsconfig.json (browser, no Node types); the config files, outside its "include",
        // through tsconfig.node.json (Node types)
        projectService: {
          allowDefaultProject: ['eslint.config.js', 'vite.config.ts'],
          defaultProject: 'tsconfig.node.json',
        },
        tsconfigRootDir: import.meta.dirname,
      },
    },
    linterOptions: { reportUnusedDisableDirectives: 'error' },
    rules: {
      eqeqeq: ['error', 'always'],
      '@typescript-eslint/naming-convention': naming,
      '@typescript-eslint/no-floating-promises': 'error',
      '@typescript-eslint/no-unused-vars': ['error', { argsIgnorePattern: '^_', caughtErrors: 'none' }],
    },
  },
  {
    files: ['src/**/*.ts'],
    languageOptions: { globals: globals.browser },
  },
  {
    files: ['eslint.config.js', 'vite.config.ts'],
    languageOptions: { globals: globals.node },
  },
);
