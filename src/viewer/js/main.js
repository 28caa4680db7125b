// quatasc's replay page: one or two runs on one timeline (docs/replay.md). Everything the
// page shows comes from the JSON the writer inlined; it makes no request to any server.
//
// window.quatascReplay, for tests and scripts (run: 0 or 1, the view; default 0):
//   ready            true once every view and plot is drawn (or the error message is shown)
//   readyTime        [ms] since the navigation started, when ready was set
//   timings          [ms] since the navigation started: views built (views), logs decoded
//                    (data), plots drawn (plots), the views' first frame drawn (render)
//   error            null, or the message the page shows instead of a robot
//   duration         [s], the longest run's
//   runs             the number of runs shown
//   robots()         the number of robots drawn
//   seek(t), time()  [s]
//   play(), pause(), playing()
//   jointValues(run) the joints as drawn [rad or m], in the log's order
//   toolPose(run)    {position: [x, y, z] m, quaternion: [w, x, y, z]} of the URDF tip link
//                    as drawn, in the scene's world frame W (z up)
//   state(run)       the state's name at the current time
//   force(run)       the drawn force [N], in W
//   links(run)       {link name: 'visual' (the URDF's own) | 'joints' (drawn from its joints)}

import { parseRun, readRuns, sampleAt, ReplayError } from './data.js';
import { Plots } from './plots.js';
import { FORCE_SCALE, RunView, TORQUE_SCALE } from './view.js';

// The page's own clock of its phases (performance.mark, read by src/viewer/bench): the
// HTML parsed up to the bundle (template.html), the bundle evaluated (three.js's modules
// first, then this one), then start()'s phases.
performance.mark('quatasc:bundle');
const api = { ready: false, readyTime: null, timings: {}, error: null, duration: 0, runs: 0, robots: () => 0 };
function mark(phase) {
  performance.mark(`quatasc:${phase}`);
  api.timings[phase] = performance.now();
}
function setReady() {
  api.readyTime = performance.now();
  api.ready = true;
}
window.quatascReplay = api;

function element(tag, className, text) {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (text !== undefined) e.textContent = text;
  return e;
}

function showError(message) {
  const app = document.getElementById('app');
  app.replaceChildren();
  const box = element('div', 'error');
  box.append(element('h1', '', 'No replay'), element('p', '', message),
    element('p', 'hint', 'The page draws no robot from a log that does not stand for its run.'));
  app.appendChild(box);
  api.error = message;
  setReady();
}

function start() {
  let runs;
  try {
    runs = readRuns(document);
  } catch (e) {
    showError(e instanceof ReplayError ? e.message : `The page's data cannot be read: ${e.message}`);
    return;
  }
  const app = document.getElementById('app');
  const viewsRow = element('div', 'views');
  app.appendChild(viewsRow);
  const views = [];
  const labels = [];
  try {
    for (const run of runs) {
      const box = element('div', 'view');
      viewsRow.appendChild(box);
      const title = element('div', 'label', run.label);
      const status = element('div', 'status');
      box.append(title, status);
      views.push(new RunView(run.scene, box));
      labels.push(status);
    }
  } catch (e) {
    showError(`The run's robot cannot be drawn: ${e.message}`);
    return;
  }
  views.forEach((v) => v.compile());
  mark('views');
  // The logs, while the GPU process compiles the shaders. A log that is no replay leaves
  // the error page: the views built so far are dropped undrawn.
  try {
    runs = runs.map(parseRun);
  } catch (e) {
    showError(e instanceof ReplayError ? e.message : `The page's data cannot be read: ${e.message}`);
    return;
  }
  views.forEach((v, k) => { v.run = runs[k]; });
  mark('data');
  const duration = Math.max(...runs.map((r) => r.t[r.rows - 1]));
  const start = Math.min(...runs.map((r) => r.t[0]));
  const legend = element('div', 'legend');
  legend.innerHTML = `<span class="swatch force"></span>force at the tool (1 cm = ${(0.01 / FORCE_SCALE).toFixed(1)} N)
    <span class="swatch torque"></span>torque, with its ring (1 cm = ${(0.01 / TORQUE_SCALE).toFixed(2)} N m)
    <span class="axes">x y z</span> frames: sensor S, hole f1`;
  app.appendChild(legend);

  // The timeline.
  const bar = element('div', 'timeline');
  const playButton = element('button', 'play', 'Play');
  const speed = element('select', 'speed');
  for (const s of [0.1, 0.25, 0.5, 1, 2, 5, 10]) {
    const o = element('option', '', `${s}×`);
    o.value = String(s);
    if (s === 1) o.selected = true;
    speed.appendChild(o);
  }
  const scrubber = element('input', 'scrubber');
  scrubber.type = 'range';
  scrubber.min = String(start);
  scrubber.max = String(duration);
  scrubber.step = 'any';
  const clock = element('span', 'clock');
  const holeView = element('button', '', 'View: hole');
  const robotView = element('button', '', 'View: robot');
  bar.append(playButton, speed, scrubber, clock, holeView, robotView);
  app.appendChild(bar);
  const plotBox = element('div', 'plots');
  app.appendChild(plotBox);

  let time = start, playing = false, last = 0;
  const plots = new Plots(runs, plotBox, duration, (t) => seek(t));

  function showViews() {
    views.forEach((view, k) => {
      const run = view.run, i = sampleAt(run, time);
      view.show(i);
      view.render();
      labels[k].textContent = `state ${run.values.state_number[i]}: ${run.state[i]}` +
        (run.hasButton ? '' : ' (button pose not logged: drawn at the nominal grasp)');
    });
    scrubber.value = String(time);
    clock.textContent = `${time.toFixed(3)} / ${duration.toFixed(3)} s`;
  }
  function update() {
    showViews();
    plots.draw(time);
  }
  function seek(t) {
    time = Math.min(duration, Math.max(start, Number(t)));
    update();
  }
  function setPlaying(on) {
    playing = on && time < duration;
    playButton.textContent = playing ? 'Pause' : 'Play';
    last = performance.now();
    if (playing) requestAnimationFrame(frame);
  }
  function frame(now) {
    if (!playing) return;
    time = Math.min(duration, time + (now - last) / 1000 * Number(speed.value));
    last = now;
    update();
    if (time >= duration) setPlaying(false); else requestAnimationFrame(frame);
  }
  const period = runs[0].rows > 1 ? (runs[0].t[runs[0].rows - 1] - runs[0].t[0]) / (runs[0].rows - 1) : 0.004;
  playButton.addEventListener('click', () => setPlaying(!playing));
  scrubber.addEventListener('input', () => seek(scrubber.value));
  holeView.addEventListener('click', () => views.forEach((v) => v.preset('hole')));
  robotView.addEventListener('click', () => views.forEach((v) => v.preset('robot')));
  window.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLSelectElement) return;
    const step = e.shiftKey ? 1.0 : period;  // one sample; a second with shift
    if (e.key === ' ') setPlaying(!playing);
    else if (e.key === 'ArrowRight') seek(time + step);
    else if (e.key === 'ArrowLeft') seek(time - step);
    else if (e.key === 'ArrowUp') speed.selectedIndex = Math.min(speed.options.length - 1, speed.selectedIndex + 1);
    else if (e.key === 'ArrowDown') speed.selectedIndex = Math.max(0, speed.selectedIndex - 1);
    else return;
    e.preventDefault();
  });
  const resize = () => { views.forEach((v) => v.resize()); plots.resize(); update(); };
  window.addEventListener('resize', resize);

  const view = (run = 0) => {
    if (!views[run]) throw new RangeError(`no run ${run}: the page shows ${views.length}`);
    return views[run];
  };
  Object.assign(api, {
    duration,
    runs: runs.length,
    robots: () => views.length,
    seek,
    time: () => time,
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    playing: () => playing,
    jointValues: (run) => view(run).jointValues(),
    toolPose: (run) => view(run).toolPose(),
    state: (run) => view(run).run.state[view(run).index],
    force: (run) => view(run).forceWorld.toArray(),
    links: (run) => ({ ...view(run).linksDrawnFrom }),
    preset: (name) => views.forEach((v) => v.preset(name)),
  });
  // The plots first (the shaders are still compiling), then the views' first frame.
  plots.resize();
  plots.draw(time);
  mark('plots');
  views.forEach((v) => v.resize());
  showViews();
  mark('render');
  setReady();
}

start();
