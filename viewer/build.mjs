// Bundles the page script and the parts of three.js it uses into one minified file
// (esbuild from the npm packages in node_modules/): node build.mjs OUT.js
import * as esbuild from 'esbuild';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const here = path.dirname(fileURLToPath(import.meta.url));
const out = process.argv[2] || path.join(here, 'dist', 'viewer.js');
await esbuild.build({
  entryPoints: [path.join(here, 'src', 'main.js')],
  bundle: true,
  format: 'iife',
  minify: true,
  target: 'es2020',
  legalComments: 'inline',
  logLevel: 'warning',
  outfile: out,
});
