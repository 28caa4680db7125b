// The replay page's frame time: plays PAGE at 1x for 5 s in headless Chromium (software
// WebGL, see ../headless.mjs) and prints the mean and worst time between frames, and the
// time until the page was ready. A figure, not a test: it depends on the machine's load.
//
//   node src/viewer/bench/frame_time.mjs PAGE.html [SECONDS]

import { statSync } from 'node:fs';
import { launch, open } from '../headless.mjs';

const [file, seconds = '5'] = process.argv.slice(2);
if (!file) {
  console.error('usage: node frame_time.mjs PAGE.html [SECONDS]');
  process.exit(1);
}
const browser = await launch();
try {
  const { page, problems, readyMs } = await open(browser, file);
  if (problems.length) throw new Error(problems.join('\n'));
  const stats = await page.evaluate((ms) => new Promise((resolve) => {
    const api = window.quatascReplay;
    api.seek(0);
    api.play();
    const frames = [];
    let last = null;
    const t0 = performance.now();
    function tick(now) {
      if (last !== null) frames.push(now - last);
      last = now;
      if (now - t0 < ms && api.playing()) requestAnimationFrame(tick);
      else {
        api.pause();
        resolve({ frames, played: api.time() });
      }
    }
    requestAnimationFrame(tick);
  }), Number(seconds) * 1000);
  const mean = stats.frames.reduce((a, b) => a + b, 0) / stats.frames.length;
  const worst = Math.max(...stats.frames);
  const readyTime = await page.evaluate(() => window.quatascReplay.readyTime);
  console.log(`page ${file}: ${(statSync(file).size / 1e6).toFixed(2)} MB, ready ${readyTime.toFixed(0)} ms after the ` +
    `navigation started (${readyMs.toFixed(0)} ms for puppeteer)`);
  console.log(`playback ${seconds} s at 1x (${stats.played.toFixed(2)} s of the run): ${stats.frames.length} frames, ` +
    `mean frame time ${mean.toFixed(1)} ms (${(1000 / mean).toFixed(1)} fps), worst ${worst.toFixed(1)} ms`);
} finally {
  await browser.close();
}
