// The page's runs: the JSON the writer (src/assembly/replay_page.cpp) inlines, each run's
// log parsed and checked again here, so that a page never draws a robot from a log that
// does not stand for it.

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

// A run of readRuns with its log parsed and checked (ReplayError naming the sample and column).
export function parseRun(run) {
  const where = `${run.dir}/log.csv`;
  const joints = run.scene.robot.joints;
  const lines = run.log.split('\n');
  if (lines[lines.length - 1] === '') lines.pop();
  const header = lines[0].split(',');
  const column = {};
  header.forEach((name, i) => { column[name] = i; });
  if (column[`q_${joints.length + 1}`] !== undefined)
    throw new ReplayError(`${where}: the log has more joints than the robot's ${joints.length}.`);
  const required = [...REQUIRED];
  for (let j = 1; j <= joints.length; ++j) required.push(`q_${j}`);
  for (const name of ['state', ...required])
    if (column[name] === undefined) throw new ReplayError(`${where}: no column '${name}'.`);
  const rows = lines.length - 1;
  if (rows < 1) throw new ReplayError(`${where}: no samples.`);
  const values = {};
  for (const name of header) if (name !== 'state') values[name] = new Float64Array(rows);
  const state = new Array(rows);
  const isRequired = new Set(required);
  for (let r = 0; r < rows; ++r) {
    const fields = lines[r + 1].split(',');
    if (fields.length !== header.length)
      throw new ReplayError(`${where}, sample ${r + 1}: ${fields.length} fields where the header has ${header.length}.`);
    for (let c = 0; c < header.length; ++c) {
      const name = header[c];
      if (name === 'state') {
        state[r] = fields[c];
        continue;
      }
      const v = fields[c] === 'nan' ? NaN : Number(fields[c]);
      if (isRequired.has(name) && !Number.isFinite(v))
        throw new ReplayError(`${where}, sample ${r + 1}: column '${name}' is '${fields[c]}', not a finite number.`);
      values[name][r] = v;
    }
    if (r > 0 && !(values.t[r] > values.t[r - 1]))
      throw new ReplayError(`${where}, sample ${r + 1}: the time does not increase.`);
  }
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
