// Headless Chromium for the browser tests and the frame-time benchmark: Debian's
// /usr/bin/chromium driven by puppeteer-core (no browser download).
//
// Flags this needs on a build machine:
//   --no-sandbox                 Chromium's sandbox refuses to run as root (CI containers)
//   --use-angle=swiftshader      software WebGL: no GPU here, and current Chromium no longer
//   --enable-unsafe-swiftshader  falls back to SwiftShader by itself (WebGL would be missing)
//   --disable-dev-shm-usage      a container's small /dev/shm makes the renderer crash

import { createRequire } from 'node:module';
import { existsSync } from 'node:fs';
import { dirname } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));

export const CHROMIUM_ARGS = ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  '--disable-dev-shm-usage'];

export async function launch(executablePath = process.env.QUATASC_CHROMIUM || '/usr/bin/chromium') {
  if (!existsSync(executablePath)) throw new Error(`${executablePath}: no Chromium (apt-get install chromium)`);
  const require = createRequire(`${here}/package.json`);
  const puppeteer = (await import(pathToFileURL(require.resolve('puppeteer-core')).href)).default;
  return puppeteer.launch({ executablePath, headless: true, args: CHROMIUM_ARGS });
}

// Opens `file` (a path) and waits for window.quatascReplay.ready (the timeout guards against
// a page that never gets ready, on a loaded machine too; it is no speed check). Records console errors,
// page errors and every request but the page's own (a replay page makes none).
export async function open(browser, file, { width = 1280, height = 800, timeout = 60000 } = {}) {
  const page = await browser.newPage();
  await page.setViewport({ width, height });
  const problems = [];
  const url = pathToFileURL(file).href;
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('request', (r) => { if (r.url() !== url) problems.push(`request: ${r.url()}`); });
  const t0 = performance.now();
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.quatascReplay && window.quatascReplay.ready, { timeout, polling: 10 });
  const readyMs = performance.now() - t0;
  return { page, problems, readyMs };
}
