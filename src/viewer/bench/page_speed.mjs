// The replay page's speed in headless Chromium (software WebGL, see ../headless.mjs): when
// it is ready, phase by phase by the page's own clock, and its mean frame time over a
// playback. Figures, not a test: they depend on the machine's load, printed with it.
//
//   node src/viewer/bench/page_speed.mjs PAGE.html [--opens N] [--seconds S]
//
// It launches one browser (timed: the cold start), opens PAGE N times in it one after the
// other (the first is the first page of a fresh browser; the others open in a running
// one), and plays the last one for S seconds at 1x.

import { readdirSync, readFileSync, statSync } from 'node:fs';
import { loadavg } from 'node:os';
import { launch, open } from '../headless.mjs';

const args = process.argv.slice(2);
const file = args.find((a, i) => !a.startsWith('--') && !(i > 0 && args[i - 1].startsWith('--')));
const option = (name, fallback) => {
  const i = args.indexOf(`--${name}`);
  if (i < 0) return fallback;
  const v = Number(args[i + 1]);
  if (!(v >= 1)) {
    console.error(`page_speed: --${name}: expected a number >= 1, got '${args[i + 1]}'`);
    process.exit(1);
  }
  return v;
};
const opens = option('opens', 5), seconds = option('seconds', 5);
if (!file) {
  console.error('usage: node page_speed.mjs PAGE.html [--opens N] [--seconds S]');
  process.exit(1);
}
const load = () => loadavg().map((v) => v.toFixed(2)).join(' ');
const PHASES = ['html', 'bundle', 'data', 'views', 'render', 'plots'];
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor((xs.length - 1) / 2)];

// The page's clock [ms after the navigation started]: the navigation's own timings and the
// page's marks (main.js), and Chromium's per-page totals of script, layout and style work.
async function timingsOf(page) {
  const t = await page.evaluate(() => {
    const nav = performance.getEntriesByType('navigation')[0];
    const marks = {};
    for (const m of performance.getEntriesByType('mark')) marks[m.name.replace('quatasc:', '')] = m.startTime;
    return { response: nav.responseEnd, interactive: nav.domInteractive, load: nav.loadEventEnd, marks,
      ready: window.quatascReplay.readyTime };
  });
  const m = await page.metrics();
  return { ...t, script: m.ScriptDuration * 1000, layout: m.LayoutDuration * 1000,
    style: m.RecalcStyleDuration * 1000, task: m.TaskDuration * 1000, layouts: m.LayoutCount };
}

function describe(t) {
  let previous = 0;
  const names = Object.keys(t.marks).sort((a, b) => t.marks[a] - t.marks[b]);
  const parts = names.map((name) => {
    const at = t.marks[name];
    const part = `${name} +${(at - previous).toFixed(0)}`;
    previous = at;
    return part;
  });
  return `ready ${t.ready.toFixed(0)} ms [${parts.join(', ')}] (file read ${t.response.toFixed(0)}; ` +
    `Chromium: script ${t.script.toFixed(0)}, layout ${t.layout.toFixed(0)} in ${t.layouts}, style ${t.style.toFixed(0)})`;
}

// The CPU time [ms] Chromium's processes (the browser, its renderers, its GPU process with
// SwiftShader's threads) have used so far, from /proc (Linux): what a page costs the
// machine whatever else runs on it, where the wall-clock times above grow with the load.
function chromiumCpuMs(rootPid) {
  const parent = new Map(), ticks = new Map();
  for (const name of readdirSync('/proc')) {
    if (!/^[0-9]+$/.test(name)) continue;
    let stat;
    try { stat = readFileSync(`/proc/${name}/stat`, 'utf8'); } catch { continue; }  // ended meanwhile
    const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');  // after "pid (comm)"
    parent.set(Number(name), Number(fields[1]));
    ticks.set(Number(name), Number(fields[11]) + Number(fields[12]));  // utime + stime
  }
  let sum = 0;
  for (const [pid, t] of ticks) {
    let p = pid;
    while (p > 1 && p !== rootPid) p = parent.get(p) ?? 0;
    if (p === rootPid) sum += t;
  }
  return sum * 10;  // USER_HZ = 100 on Linux
}

console.log(`page ${file}: ${(statSync(file).size / 1e6).toFixed(2)} MB; load average ${load()}`);
const launched = performance.now();
const browser = await launch();
const launchMs = performance.now() - launched;
try {
  const results = [];
  let page;
  for (let k = 0; k < opens; ++k) {
    if (page) await page.close();
    const cpu0 = chromiumCpuMs(browser.process().pid);
    const opened = await open(browser, file);
    const cpuMs = chromiumCpuMs(browser.process().pid) - cpu0;
    if (opened.problems.length) throw new Error(opened.problems.join('\n'));
    page = opened.page;
    const t = await timingsOf(page);
    results.push({ ...t, cpuMs });
    console.log(`open ${k + 1}${k ? '' : ' (fresh browser)'}: ${describe(t)}; Chromium's CPU time ${cpuMs.toFixed(0)} ms; ` +
      `puppeteer ${opened.readyMs.toFixed(0)} ms` +
      (k ? '' : `, after a launch of ${launchMs.toFixed(0)} ms`));
  }
  if (opens > 1) {
    const warm = results.slice(1).map((t) => t.ready), cpu = results.slice(1).map((t) => t.cpuMs);
    console.log(`ready: first page ${results[0].ready.toFixed(0)} ms (+ launch ${launchMs.toFixed(0)} ms), in a running ` +
      `browser median ${median(warm).toFixed(0)} ms (${Math.min(...warm).toFixed(0)}-${Math.max(...warm).toFixed(0)}, ` +
      `${warm.length} opens), Chromium's CPU time per open median ${median(cpu).toFixed(0)} ms; load average ${load()}`);
  }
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
  }), seconds * 1000);
  const mean = stats.frames.reduce((a, b) => a + b, 0) / stats.frames.length;
  const worst = Math.max(...stats.frames);
  console.log(`playback ${seconds} s at 1x (${stats.played.toFixed(2)} s of the run): ${stats.frames.length} frames, ` +
    `mean frame time ${mean.toFixed(1)} ms (${(1000 / mean).toFixed(1)} fps), worst ${worst.toFixed(1)} ms; ` +
    `load average ${load()}`);
} finally {
  await browser.close();
}
