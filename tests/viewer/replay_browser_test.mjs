// The replay page in a real browser (headless Chromium, src/viewer/headless.mjs). One case
// per ctest test (tests/viewer/CMakeLists.txt):
//
//   node replay_browser_test.mjs page  --viewer DIR --fk FK --task TASK --run RUN_DIR [--screenshot PNG]
//   node replay_browser_test.mjs side  --viewer DIR --fk FK --task TASK --run A --task2 TASK_B --run2 B --bench BENCH --work DIR
//   node replay_browser_test.mjs bad   --viewer DIR --run RUN_DIR --bench BENCH --work DIR
//   node replay_browser_test.mjs robot --viewer DIR --fk FK --task TASK --run RUN_DIR
//   node replay_browser_test.mjs visuals --viewer DIR --fk FK --task TASK --run RUN_DIR --bench BENCH --work DIR
//   node replay_browser_test.mjs compare --viewer DIR --fk FK --task TASK --bench BENCH --work DIR
//
// `page`: no console error and no request; ready; at five times toolPose() equals the tip
// pose by quatasc's C++ kinematics (FK, the quatasc-viewer-fk-reference program) within
// 1e-6 m and 1e-6 rad, jointValues() the log's q, state() the log's state, force() the
// logged force rotated into the world; state() at every state change; the canvas not
// blank; a screenshot at the start of reorient. `side`: `quatasc-bench replay A B` shows
// both robots, each at its own log. `bad`: a missing, truncated and NaN-holding log give a
// page with the message and no robot, and `quatasc-bench replay` says so (exit 1).
// `robot`: the page of a run against a robot over EGM (tests/viewer/egm_run.cmake): the
// robot at the FK of its log, the button (its pose not logged) at the nominal grasp, said so.
// `visuals`: the run's URDF given primitive visuals (box, cylinder, sphere): urdf-loader
// draws them, the other links are drawn from the joints, and the pose is still the FK's.
// `compare`: `quatasc-bench compare` writes the side-by-side page of its most different
// pair, both runs named in it and in compare.md, both robots drawn; not with --no-replay.
// `page` also clicks a plot (it seeks) and presses the keys (space plays and pauses, the
// arrows step one sample).

import { execFileSync, spawnSync } from 'node:child_process';
import { copyFileSync, cpSync, mkdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

const [kind, ...rest] = process.argv.slice(2);
const arg = {};
for (let i = 0; i < rest.length; i += 2) arg[rest[i].replace(/^--/, '')] = rest[i + 1];
const { launch, open } = await import(`${arg.viewer}/headless.mjs`);

let failures = 0;
function check(ok, what) {
  if (!ok) {
    failures += 1;
    console.log(`FAIL: ${what}`);
  }
}

// Rows (1 = the first sample) of log.csv at which to compare: the first, the first of each
// state (its transitions), and five spread over the run, one the start of reorient.
function readLog(dir) {
  const lines = readFileSync(join(dir, 'log.csv'), 'utf8').trimEnd().split('\n');
  const header = lines[0].split(',');
  const rows = lines.slice(1).map((l) => l.split(','));
  const col = (name) => header.indexOf(name);
  return { header, rows, col };
}

function fkReference(task, dir, rows) {
  return JSON.parse(execFileSync(arg.fk, [task, join(dir, 'log.csv'), ...rows.map(String)], { encoding: 'utf8' }));
}

// The angle between two unit quaternions [w, x, y, z] [rad], from the vector part of
// conj(a) b (acos of the dot product would lose the digits near 1e-6).
function angleBetween(a, b) {
  const [aw, ax, ay, az] = a, [bw, bx, by, bz] = b;
  const w = aw * bw + ax * bx + ay * by + az * bz;
  const x = aw * bx - ax * bw - ay * bz + az * by;
  const y = aw * by + ax * bz - ay * bw - az * bx;
  const z = aw * bz - ax * by + ay * bx - az * bw;
  return 2 * Math.atan2(Math.hypot(x, y, z), Math.abs(w));
}

const distance = (a, b) => Math.hypot(...a.map((v, i) => v - b[i]));

// What the page draws at each time (one evaluate for all: a seek each).
const drawnAt = (page, run, times) => page.evaluate((times, run) => times.map((t) => {
  const api = window.quatascReplay;
  api.seek(t);
  return { time: api.time(), pose: api.toolPose(run), q: api.jointValues(run), state: api.state(run),
    force: api.force(run) };
}), times, run);

async function compareAt(page, run, reference, label) {
  const drawn = await drawnAt(page, run, reference.map((r) => r.t));
  reference.forEach((ref, k) => {
    const d = drawn[k];
    const where = `${label} row ${ref.row} (t = ${ref.t} s)`;
    const dp = distance(d.pose.position, ref.position), dr = angleBetween(d.pose.quaternion, ref.quaternion);
    check(dp <= 1e-6, `${where}: toolPose position is ${dp} m from the C++ FK`);
    check(dr <= 1e-6, `${where}: toolPose orientation is ${dr} rad from the C++ FK`);
    check(d.q.length === ref.q.length && d.q.every((v, i) => v === ref.q[i]),
      `${where}: jointValues ${d.q} are not the log's ${ref.q}`);
    check(d.state === ref.state, `${where}: state() '${d.state}', the log '${ref.state}'`);
    check(distance(d.force, ref.force) <= 1e-9, `${where}: force() ${d.force}, the log in W ${ref.force}`);
    console.log(`${where}: |dp| ${dp.toExponential(2)} m, angle ${dr.toExponential(2)} rad, state ${d.state}`);
  });
}

// The luminance variance of each 3D view's canvas (0 for a blank one).
const canvasVariance = (page) => page.evaluate(() => [...document.querySelectorAll('.view canvas')].map((c) => {
  const copy = document.createElement('canvas');
  copy.width = c.width;
  copy.height = c.height;
  const g = copy.getContext('2d');
  g.drawImage(c, 0, 0);
  const d = g.getImageData(0, 0, c.width, c.height).data;
  let sum = 0, sum2 = 0;
  const n = d.length / 4;
  for (let i = 0; i < d.length; i += 4) {
    const y = 0.2126 * d[i] + 0.7152 * d[i + 1] + 0.0722 * d[i + 2];
    sum += y;
    sum2 += y * y;
  }
  return sum2 / n - (sum / n) ** 2;
}));

async function casePage(browser) {
  const file = join(arg.run, 'replay.html');
  const size = statSync(file).size;
  console.log(`${file}: ${(size / 1e6).toFixed(2)} MB`);
  check(size <= 3e6, `the page is ${size} bytes, more than 3 MB`);
  const { page, problems, readyMs } = await open(browser, file);
  const readyTime = await page.evaluate(() => window.quatascReplay.readyTime);
  console.log(`ready ${readyTime.toFixed(0)} ms after the navigation started (the page's clock), ` +
    `${readyMs.toFixed(0)} ms for puppeteer (headless Chromium, software WebGL; a figure, not a check)`);
  const api = await page.evaluate(() => ({ error: window.quatascReplay.error, duration: window.quatascReplay.duration,
    robots: window.quatascReplay.robots() }));
  check(api.error === null, `the page shows an error: ${api.error}`);
  check(api.robots === 1, `${api.robots} robots drawn`);
  const log = readLog(arg.run);
  const t = log.col('t'), state = log.col('state');
  check(Math.abs(api.duration - Number(log.rows[log.rows.length - 1][t])) < 1e-12, `duration ${api.duration}`);
  const reorient = log.rows.findIndex((r) => r[state] === 'reorient') + 1;
  check(reorient > 0, 'the run has a reorient state');
  const n = log.rows.length;
  const rows = [...new Set([1, Math.round(n * 0.3), reorient, Math.round(n * 0.7), n])];
  await compareAt(page, 0, fkReference(arg.task, arg.run, rows), 'run');
  // state() follows the state column at every change of state, and just before it.
  const changes = [];
  log.rows.forEach((r, i) => { if (i === 0 || r[state] !== log.rows[i - 1][state]) changes.push(i); });
  const probe = changes.flatMap((i) => (i > 0 ? [i - 1, i] : [i]));
  const states = await drawnAt(page, 0, probe.map((i) => Number(log.rows[i][t])));
  probe.forEach((i, k) => check(states[k].state === log.rows[i][state],
    `state() at row ${i + 1}: '${states[k].state}', the log '${log.rows[i][state]}'`));
  console.log(`state() at ${changes.length} state changes and before each: ` +
    changes.map((i) => log.rows[i][state]).join(' -> '));
  // The start of reorient, looking at the hole: the docs' screenshot.
  await page.evaluate((t) => { window.quatascReplay.seek(t); window.quatascReplay.preset('hole'); },
    Number(log.rows[reorient - 1][t]));
  const variance = await canvasVariance(page);
  console.log(`canvas luminance variance ${variance.map((v) => v.toFixed(0))}`);
  check(variance.length === 1 && variance[0] > 100, 'the 3D view is blank');
  if (arg.screenshot) {
    await page.screenshot({ path: arg.screenshot });
    console.log(`screenshot: ${arg.screenshot}`);
  }
  // Clicking a plot seeks; space plays and pauses; the right arrow steps one sample.
  const plot = await page.$('.plot');
  const box = await plot.boundingBox();
  await plot.click({ offset: { x: box.width * 0.5, y: box.height * 0.5 } });
  const clicked = await page.evaluate(() => window.quatascReplay.time() / window.quatascReplay.duration);
  check(clicked > 0.4 && clicked < 0.6, `a click in the middle of a plot seeks to ${clicked} of the run`);
  const t0 = await page.evaluate(() => window.quatascReplay.time());
  await page.keyboard.press('ArrowRight');
  const t1 = await page.evaluate(() => window.quatascReplay.time());
  check(Math.abs(t1 - t0 - 0.004) < 1e-9, `the right arrow stepped ${t1 - t0} s, not one sample (0.004 s)`);
  await page.keyboard.press('Space');
  const playing = await page.evaluate(() => window.quatascReplay.playing());
  await page.keyboard.press('Space');
  const paused = await page.evaluate(() => !window.quatascReplay.playing());
  check(playing && paused, `space: playing ${playing}, then paused ${paused}`);
  console.log(`a click seeks to ${(clicked * 100).toFixed(1)} % of the run; keys step and play`);
  check(problems.length === 0, problems.join('\n'));
}

async function caseRobot(browser) {
  const { page, problems } = await open(browser, join(arg.run, 'replay.html'));
  const shown = await page.evaluate(() => ({ error: window.quatascReplay.error, robots: window.quatascReplay.robots(),
    status: document.querySelector('.status').textContent }));
  check(shown.error === null && shown.robots === 1, `error ${shown.error}, ${shown.robots} robots`);
  const n = readLog(arg.run).rows.length;
  await compareAt(page, 0, fkReference(arg.task, arg.run, [1, Math.round(n / 2), n]), 'EGM run');
  check(shown.status.includes('button pose not logged: drawn at the nominal grasp'), `status: ${shown.status}`);
  console.log(`status: ${shown.status}`);
  const variance = await canvasVariance(page);
  check(variance[0] > 100, 'the 3D view is blank');
  check(problems.length === 0, problems.join('\n'));
}

async function caseVisuals(browser) {
  rmSync(arg.work, { recursive: true, force: true });
  mkdirSync(arg.work, { recursive: true });
  cpSync(join(arg.run, 'log.csv'), join(arg.work, 'log.csv'));
  const scene = JSON.parse(readFileSync(join(arg.run, 'replay_scene.json'), 'utf8'));
  const visuals = {
    link_1: '<box size="0.2 0.2 0.3"/>', link_2: '<cylinder radius="0.06" length="0.36"/>',
    link_3: '<sphere radius="0.08"/>',
  };
  for (const [link, geometry] of Object.entries(visuals)) {
    const pattern = new RegExp(`<link name="${link}"\\s*>`);
    check(pattern.test(scene.robot.urdf), `the URDF has no <link name="${link}">`);
    scene.robot.urdf = scene.robot.urdf.replace(pattern, (m) =>
      `${m}<visual><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry>${geometry}</geometry>` +
      '<material name="blue"><color rgba="0.2 0.3 0.8 1"/></material></visual>');
  }
  // As the writer does: '<' escaped, so that the JSON can sit in the page's <script>.
  writeFileSync(join(arg.work, 'replay_scene.json'), JSON.stringify(scene, null, 1).replaceAll('<', '\\u003c'));
  const file = join(arg.work, 'replay.html');
  execFileSync(arg.bench, ['replay', arg.work, '--out', file], { stdio: 'inherit' });
  const { page, problems } = await open(browser, file);
  const links = await page.evaluate(() => window.quatascReplay.links());
  for (const link of Object.keys(visuals)) check(links[link] === 'visual', `${link} drawn from ${links[link]}`);
  check(links.link_4 === 'joints', `link_4 drawn from ${links.link_4}`);
  console.log(`links: ${JSON.stringify(links)}`);
  const n = readLog(arg.work).rows.length;
  await compareAt(page, 0, fkReference(arg.task, arg.work, [1, Math.round(n / 2), n]), 'with visuals');
  const variance = await canvasVariance(page);
  check(variance[0] > 100, 'the 3D view is blank');
  check(problems.length === 0, problems.join('\n'));
}

async function caseSide(browser) {
  mkdirSync(arg.work, { recursive: true });
  const file = join(arg.work, 'side_by_side.html');
  execFileSync(arg.bench, ['replay', arg.run, arg.run2, '--out', file], { stdio: 'inherit' });
  const { page, problems } = await open(browser, file);
  const robots = await page.evaluate(() => [window.quatascReplay.runs, window.quatascReplay.robots()]);
  check(robots[0] === 2 && robots[1] === 2, `runs, robots: ${robots}`);
  for (const [k, dir, task] of [[0, arg.run, arg.task], [1, arg.run2, arg.task2]]) {
    const n = readLog(dir).rows.length;
    await compareAt(page, k, fkReference(task, dir, [1, Math.round(n / 2), n]), `view ${k}`);
  }
  const variance = await canvasVariance(page);
  console.log(`canvas luminance variance ${variance.map((v) => v.toFixed(0))}`);
  check(variance.length === 2 && variance.every((v) => v > 100), 'a 3D view is blank');
  check(problems.length === 0, problems.join('\n'));
}

// `quatasc-bench compare` of two weightings on one draw writes the side-by-side page of its
// most different pair (the only pair here), names both runs in it and in compare.md, and
// the page draws both robots, each at its own log; with --no-replay it writes none.
async function caseCompare(browser) {
  const sweep = ['--task', arg.task, '--solvers', 'active_set', '--weightings', 'paper,identity',
    '--representations', 'quaternion', '--seeds', '1', '--jobs', '2', '-q'];
  const out = join(arg.work, 'compare');
  rmSync(out, { recursive: true, force: true });
  execFileSync(arg.bench, ['compare', ...sweep, '--out', out], { stdio: 'inherit' });
  const file = join(out, 'most_different', 'replay.html');
  const labels = ['active_set / paper / quaternion, seed 1', 'active_set / identity / quaternion, seed 1'];
  let html = '';
  try { html = readFileSync(file, 'utf8'); } catch { check(false, `${file}: not written`); return; }
  const md = readFileSync(join(out, 'compare.md'), 'utf8');
  for (const label of labels) {
    check(html.includes(label), `the page does not name '${label}'`);
    check(md.includes(`| ${label} |`), `compare.md does not name '${label}'`);
  }
  check(md.includes('**`most_different/replay.html`**'), 'compare.md does not say where the page is');
  check(md.includes("The reruns reproduced the sweep's rows"), "compare.md: the reruns did not reproduce the rows");
  const { page, problems } = await open(browser, file);
  const shown = await page.evaluate(() => [window.quatascReplay.runs, window.quatascReplay.robots(),
    [...document.querySelectorAll('.view .label')].map((e) => e.textContent)]);
  check(shown[0] === 2 && shown[1] === 2, `runs, robots: ${shown.slice(0, 2)}`);
  check(labels.every((l, k) => (shown[2][k] || '').startsWith(l)), `the views' labels: ${shown[2]}`);
  const dirs = ['active_set_paper_quaternion_seed1', 'active_set_identity_quaternion_seed1'].map((d) =>
    join(out, 'most_different', d));
  for (const [k, dir] of dirs.entries()) {
    const n = readLog(dir).rows.length;
    await compareAt(page, k, fkReference(arg.task, dir, [1, Math.round(n / 2), n]), `view ${k}`);
  }
  const variance = await canvasVariance(page);
  check(variance.length === 2 && variance.every((v) => v > 100), `a 3D view is blank: ${variance}`);
  check(problems.length === 0, problems.join('\n'));
  const off = join(arg.work, 'compare_no_replay');
  rmSync(off, { recursive: true, force: true });
  execFileSync(arg.bench, ['compare', ...sweep, '--out', off, '--no-replay'], { stdio: 'inherit' });
  let exists = true;
  try { statSync(join(off, 'most_different')); } catch { exists = false; }
  check(!exists, '--no-replay: most_different/ written');
  check(!readFileSync(join(off, 'compare.md'), 'utf8').includes('most different pair'),
    '--no-replay: compare.md has the pair');
}

async function caseBad(browser) {
  rmSync(arg.work, { recursive: true, force: true });
  const log = readFileSync(join(arg.run, 'log.csv'), 'utf8');
  const lines = log.split('\n');
  const header = lines[0].split(',');
  const fz = header.indexOf('Fz');
  const nan = lines.map((l, i) => (i === 3 ? l.split(',').map((v, c) => (c === fz ? 'nan' : v)).join(',') : l));
  const cases = [
    ['missing', null, 'log.csv: missing'],
    ['truncated', log.slice(0, Math.floor(log.length / 2)), 'truncated'],
    ['nan', nan.join('\n'), "log.csv:4: column 'Fz' is 'nan'"],
  ];
  for (const [name, text, message] of cases) {
    const dir = join(arg.work, name);
    mkdirSync(dir, { recursive: true });
    copyFileSync(join(arg.run, 'replay_scene.json'), join(dir, 'replay_scene.json'));
    if (text !== null) writeFileSync(join(dir, 'log.csv'), text);
    const file = join(dir, 'replay.html');
    const r = spawnSync(arg.bench, ['replay', dir, '--out', file], { encoding: 'utf8' });
    check(r.status === 1, `${name}: quatasc-bench replay exits ${r.status}`);
    check(r.stderr.includes(message), `${name}: stderr '${r.stderr.trim()}' lacks '${message}'`);
    const { page, problems } = await open(browser, file);
    const shown = await page.evaluate(() => ({ error: window.quatascReplay.error, robots: window.quatascReplay.robots(),
      canvases: document.querySelectorAll('canvas').length, text: document.body.innerText }));
    check(shown.error && shown.error.includes(message), `${name}: the page's error '${shown.error}'`);
    check(shown.text.includes(message), `${name}: the message is not shown in the page`);
    check(shown.robots === 0 && shown.canvases === 0, `${name}: ${shown.robots} robots, ${shown.canvases} canvases`);
    check(problems.length === 0, problems.join('\n'));
    console.log(`${name}: the page says "${shown.error}"`);
    await page.close();
  }
  cpSync(arg.run, join(arg.work, 'good'), { recursive: true });  // the good run still replays
  const r = spawnSync(arg.bench, ['replay', join(arg.work, 'good'), '--out', join(arg.work, 'good.html')]);
  check(r.status === 0, `a good run: quatasc-bench replay exits ${r.status}`);
}

const browser = await launch();
try {
  if (kind === 'page') await casePage(browser);
  else if (kind === 'side') await caseSide(browser);
  else if (kind === 'bad') await caseBad(browser);
  else if (kind === 'visuals') await caseVisuals(browser);
  else if (kind === 'robot') await caseRobot(browser);
  else if (kind === 'compare') await caseCompare(browser);
  else throw new Error(`unknown case '${kind}'`);
} finally {
  await browser.close();
}
if (failures) {
  console.log(`${failures} check(s) failed`);
  process.exit(1);
}
console.log('all checks passed');
