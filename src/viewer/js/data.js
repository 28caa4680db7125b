// The page's runs: the JSON the writer (src/assembly/replay_page.cpp) inlines, each run's
// log (its columns as base64 doubles, its states as runs of samples) decoded and checked
// again here, so that a page never draws a robot from a log that does not stand for it.

export class ReplayError extends Error {}

// Columns that must hold a finite number in every row (beside q_1..q_n); the others the
// page uses may be NaN (a robot over the network knows no button pose, depth or tilt).
const REQUIRED = ['t', 'state_number', 'Fx', 'Fy', 'Fz', 'Tx', 'Ty', 'Tz', 'phi_deg', 'theta_deg', 'psi_deg',
  'omega_redundant'];

// The page's runs as the writer inlined them, their logs not parsed yet (parseRun): the
// scenes are enough to build the views while the logs are decoded.
export function readRuns(document) {
  const element = document.getElementById('quatasc-replay-data');
  if (!element) throw new ReplayError('This page holds no run data.');
  let data;
  try {
    data = JSON.parse(element.textContent);
  } catch (e) {
    throw new ReplayError(`The page's run data is not JSON (${e.message}): the page is damaged.`);
  }
  if (data.error) throw new ReplayError(data.error);
  if (!Array.isArray(data.runs) || data.runs.length < 1 || data.runs.length > 2)
    throw new ReplayError('The page holds no run.');
  return data.runs;
}

// A column of the page's log: base64 of little-endian doubles (the writer's
// base64_doubles), decoded into a Float64Array of `rows` values.
function decodeColumn(text, rows, where, name) {
  let binary;
  try {
    binary = atob(text);
  } catch (e) {
    throw new ReplayError(`${where}: column '${name}' of the page is not base64: the page is damaged.`);
  }
  if (binary.length !== rows * 8)
    throw new ReplayError(`${where}: column '${name}' of the page holds ${binary.length / 8} samples, not ${rows}: ` +
      'the page is damaged.');
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  return new Float64Array(bytes.buffer);
}

// Typed arrays are in the machine's byte order; the page's doubles are little-endian.
const LITTLE_ENDIAN = new Uint8Array(new Float64Array([1]).buffer)[7] === 0x3f;

// A run of readRuns with its log decoded and checked (ReplayError naming the sample and column).
export function parseRun(run) {
  const where = `${run.dir}/log.csv`;
  const joints = run.scene.robot.joints;
  const log = run.log;
  if (!LITTLE_ENDIAN) throw new ReplayError('This browser stores numbers big-endian: the page cannot read its log.');
  if (!log || !Number.isInteger(log.rows) || !log.columns || !Array.isArray(log.states))
    throw new ReplayError(`${where}: the page holds no log: the page is damaged.`);
  const rows = log.rows;
  if (rows < 1) throw new ReplayError(`${where}: no samples.`);
  if (log.columns[`q_${joints.length + 1}`] !== undefined)
    throw new ReplayError(`${where}: the log has more joints than the robot's ${joints.length}.`);
  const required = [...REQUIRED];
  for (let j = 1; j <= joints.length; ++j) required.push(`q_${j}`);
  for (const name of required)
    if (log.columns[name] === undefined) throw new ReplayError(`${where}: no column '${name}'.`);
  const values = {};
  for (const [name, text] of Object.entries(log.columns)) values[name] = decodeColumn(text, rows, where, name);
  for (const name of required) {
    const v = values[name];
    for (let r = 0; r < rows; ++r)
      if (!Number.isFinite(v[r]))
        throw new ReplayError(`${where}, sample ${r + 1}: column '${name}' is '${v[r]}', not a finite number.`);
  }
  for (let r = 1; r < rows; ++r)
    if (!(values.t[r] > values.t[r - 1]))
      throw new ReplayError(`${where}, sample ${r + 1}: the time does not increase.`);
  // The states: runs of samples [first sample, name], from sample 0 on.
  const state = new Array(rows);
  log.states.forEach(([first, name], k) => {
    const end = k + 1 < log.states.length ? log.states[k + 1][0] : rows;
    if (!Number.isInteger(first) || (k === 0) !== (first === 0) || !(end > first) || end > rows ||
      typeof name !== 'string')
      throw new ReplayError(`${where}: the page's states are damaged (entry ${k + 1}).`);
    state.fill(name, first, end);
  });
  if (log.states.length === 0) throw new ReplayError(`${where}: the page's states are damaged (none).`);
  const q = [];
  for (let j = 1; j <= joints.length; ++j) q.push(values[`q_${j}`]);
  const hasButton = values.button_x !== undefined && Number.isFinite(values.button_x[0]);
  return { label: run.label, dir: run.dir, scene: run.scene, rows, t: values.t, values, state, q, hasButton };
}

// The last sample at or before time t (the first before the run starts).
export function sampleAt(run, t) {
  const times = run.t;
  if (!(t >= times[0])) return 0;
  let lo = 0, hi = run.rows - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (times[mid] <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}
