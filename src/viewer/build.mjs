// Builds the replay page template: the viewer (js/, with three.js and urdf-loader from
// node_modules, pinned by package-lock.json) bundled by esbuild into one inline script of
// template.html. The C++ writer (src/assembly/replay_page.cpp) fills in the runs' data.
//
//   node build.mjs OUT_DIR     writes OUT_DIR/replay_template.html

import { build } from 'esbuild';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = process.argv[2];
if (!out) {
  console.error('usage: node build.mjs OUT_DIR');
  process.exit(1);
}
const result = await build({
  entryPoints: [join(here, 'js', 'main.js')],
  bundle: true,
  format: 'iife',
  minify: true,
  target: 'es2020',
  write: false,
  logLevel: 'warning',
  legalComments: 'inline',
});
// Inside a <script> element the bundle must not close it.
const bundle = result.outputFiles[0].text.replaceAll('</script', '<\\/script');
if (bundle.includes('/*QUATASC_REPLAY_DATA*/')) throw new Error('the bundle holds the data marker');
const template = readFileSync(join(here, 'template.html'), 'utf8');
const page = template.replace('/*QUATASC_VIEWER_BUNDLE*/', () => bundle);
mkdirSync(out, { recursive: true });
writeFileSync(join(out, 'replay_template.html'), page);
console.log(`viewer: ${join(out, 'replay_template.html')} (${(page.length / 1024).toFixed(0)} KiB)`);
