// Development-only mock of `iadctl serve` (docs/serve.md): serves apps/iadctl/web/* and speaks
// the WebSocket protocol with a toy admittance per axis (m dv/dt = f - c v, 2 ms steps, |v| <=
// velocity_max, a hard wall at the bounds or, with the limits off, at the end stops). Not used by
// the product or by scripts/test-web; it needs npm `ws` (e.g. npm install --prefix /tmp/webdev ws
// and NODE_PATH=/tmp/webdev/node_modules).
//
//   node tests/web/mock_server.mjs [serve] [--port 0] [--bind 127.0.0.1] [--seconds S] [--out F]
//                                  [--read-only] [--limits-off]
//   (prints "serving http://HOST:PORT/" like the real binary)
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);  // honours NODE_PATH
const { WebSocketServer } = require('ws');

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = path.resolve(here, '../../apps/iadctl/web');

const args = process.argv.slice(2).filter((a) => a !== 'serve');
const opt = (name, dflt) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : dflt; };
const port = +opt('--port', 8080), bind = opt('--bind', '127.0.0.1');
const seconds = +opt('--seconds', 0), readOnly = args.includes('--read-only');
const limitsOff = args.includes('--limits-off');  // to see the browser test catch a wall violation

const hello = {
  type: 'hello', version: 1, period: 0.002, device: 'sim', read_only: readOnly,
  axes: ['x', 'y', 'z', 'theta'],
  bounds: { lower: [0, 0, 0, -1.047], upper: [3.3, 2.15, 0.52, 1.047] },
  travel: { lower: [-0.05, -0.05, -0.05, -1.1], upper: [3.35, 2.2, 0.57, 1.1] },
  velocity_max: [0.7, 0.7, 0.35, 1.0], bound_tolerance: [0.03, 0.03, 0.03, 0.03],
  controllers: ['open-loop', 'pid', 'computed-torque'],
  ranges: { payload: [0, 113], admittance_mass: [[5, 200], [5, 200], [5, 200], [0.5, 20]],
            admittance_damping: [[0, 300], [0, 300], [0, 300], [0, 30]] },
  settings: { controller: 'computed-torque', payload: 0, admittance_mass: [36, 36, 36, 3.6],
              admittance_damping: [60, 60, 60, 6], virtual_limits: true },
  fault_kinds: ['dropout', 'nan', 'spike', 'stuck-force', 'encoder-glitch', 'current-limit',
                'payload-drop', 'payload-add', 'overrun', 'release', 'time-jump', 'time-reverse',
                'estop', 'enabling-release'],
  maze: [[0, 0], [0.06, 0], [0.06, 0.015], [0.01, 0.015], [0.01, 0.03], [0.06, 0.03],
         [0.06, 0.045], [0.01, 0.045], [0.01, 0.06], [0.07, 0.06]],
  circle_radius: 0.25, log: '/log.csv',
};

// ---- the toy plant --------------------------------------------------------------------------
const T = 0.002;
const sim = {
  t: 0, x: [1.65, 1.075, 0.26, 0], v: [0, 0, 0, 0], vd: [0, 0, 0, 0], f: [0, 0, 0, 0],
  hand: [0, 0, 0, 0], handAt: -1e9, handValue: [0, 0, 0, 0], settings: { ...structuredClone(hello.settings), virtual_limits: !limitsOff },
  faults: [], calm: 0, periods: 0,
};
const log = ['t,x,y,z,theta,vx,vy,vz,vtheta,fx,fy,fz,tz'];
function step() {
  const s = sim, S = s.settings;
  s.t += T; s.periods++;
  const decay = Math.exp(-(s.t - s.handAt) / 0.2);  // the hand force decays from its last message
  const stopped = s.faults.length > 0;
  for (let i = 0; i < 4; i++) {
    s.hand[i] = stopped ? 0 : s.handValue[i] * decay;
    s.f[i] = s.hand[i] + (Math.random() - 0.5) * 0.2;
    const m = S.admittance_mass[i], c = S.admittance_damping[i];
    s.vd[i] += T * (s.hand[i] - c * s.vd[i]) / m;
    const vm = hello.velocity_max[i];
    s.vd[i] = Math.max(-vm, Math.min(vm, s.vd[i]));
    s.v[i] += (s.vd[i] - s.v[i]) * (T / 0.01);     // the device follows with a 10 ms lag
    s.x[i] += T * s.v[i];
    const lo = S.virtual_limits ? hello.bounds.lower[i] : hello.travel.lower[i];
    const hi = S.virtual_limits ? hello.bounds.upper[i] : hello.travel.upper[i];
    if (s.x[i] > hi) { s.x[i] = hi; s.v[i] = Math.min(0, s.v[i]); s.vd[i] = Math.min(0, s.vd[i]); }
    if (s.x[i] < lo) { s.x[i] = lo; s.v[i] = Math.max(0, s.v[i]); s.vd[i] = Math.max(0, s.vd[i]); }
  }
  s.calm = s.hand.every((f) => Math.abs(f) < 1.5) ? s.calm + T : 0;
  if (s.periods % 10 === 0) log.push([s.t, ...s.x, ...s.v, ...s.f].map((v) => +v.toFixed(5)).join(','));
  if (log.length > 200000) log.splice(1, 100000);
}

// ---- HTTP -----------------------------------------------------------------------------------
const types = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8',
                '.css': 'text/css; charset=utf-8' };
const server = http.createServer((req, res) => {
  const url = new URL(req.url, 'http://x');
  if (url.pathname === '/log.csv') {
    res.writeHead(200, { 'content-type': 'text/csv' });
    res.end(log.join('\n') + '\n');
    return;
  }
  const name = url.pathname === '/' ? 'index.html' : url.pathname.slice(1);
  if (!['index.html', 'app.js', 'style.css'].includes(name)) { res.writeHead(404); res.end('not found\n'); return; }
  res.writeHead(200, { 'content-type': types[path.extname(name)], 'cache-control': 'no-store' });
  res.end(fs.readFileSync(path.join(webDir, name)));
});

// ---- WebSocket ------------------------------------------------------------------------------
const wss = new WebSocketServer({ noServer: true, maxPayload: 65536 });
server.on('upgrade', (req, sock, head) => {
  if (new URL(req.url, 'http://x').pathname !== '/ws') { sock.destroy(); return; }
  wss.handleUpgrade(req, sock, head, (ws) => wss.emit('connection', ws));
});
let owner = null, ownerSeen = 0;
const clients = new Set();
const inRange = (v, [lo, hi]) => typeof v === 'number' && isFinite(v) && v >= lo && v <= hi;

wss.on('connection', (ws) => {
  const c = { ws, ignored: 0, stamps: [] };
  clients.add(c);
  ws.send(JSON.stringify({ ...hello, settings: sim.settings }));
  ws.on('close', () => { clients.delete(c); if (owner === c) owner = null; });
  ws.on('message', (data, isBinary) => {
    const now = Date.now();
    c.stamps = c.stamps.filter((s) => now - s < 1000); c.stamps.push(now);
    let m = null;
    try { m = isBinary || data.length > 4096 || c.stamps.length > 200 ? null : JSON.parse(data); } catch { /* */ }
    if (!m || typeof m !== 'object' || readOnly) { c.ignored++; return; }
    const reply = (ok, message = '') => ws.send(JSON.stringify({ type: 'reply', for: m.type, ok, message }));
    if (m.type === 'force') {
      if (!Array.isArray(m.value) || m.value.length !== 4 || !m.value.every(Number.isFinite)) { c.ignored++; return; }
      if (!owner) owner = c;
      if (owner !== c) { c.ignored++; return; }
      ownerSeen = now;
      sim.handValue = m.value.slice(); sim.handAt = sim.t;
      return;
    }
    if (owner && owner !== c) { c.ignored++; return; }
    const R = hello.ranges;
    if (m.type === 'set') {
      const v = m.value;
      const ok4 = (rs) => Array.isArray(v) && v.length === 4 && v.every((x, i) => inRange(x, rs[i]));
      const good = m.key === 'controller' ? hello.controllers.includes(v)
        : m.key === 'payload' ? inRange(v, R.payload)
        : m.key === 'admittance_mass' ? ok4(R.admittance_mass)
        : m.key === 'admittance_damping' ? ok4(R.admittance_damping)
        : m.key === 'virtual_limits' ? typeof v === 'boolean' : false;
      if (good) sim.settings[m.key] = v;
      reply(good, good ? '' : `bad ${m.key}: ${JSON.stringify(v)}`);
    } else if (m.type === 'fault') {
      const kind = String(m.spec || '').split('@')[0];
      const good = hello.fault_kinds.includes(kind) && /@\d/.test(m.spec);
      if (good) sim.faults.push(kind === 'estop' ? 'estop' : kind);
      reply(good, good ? '' : `cannot parse '${m.spec}'`);
    } else if (m.type === 'reset_faults') {
      sim.faults = [];
      reply(true);
    } else c.ignored++;
  });
});

// the loop: 10 steps of 2 ms every 20 ms, then a state to every client
const t0 = Date.now();
let stepsDone = 0;
setInterval(() => {
  const due = Math.floor((Date.now() - t0) / 2);
  while (stepsDone < due) { step(); stepsDone++; }
  if (owner && Date.now() - ownerSeen > 2000) owner = null;
  const mode = sim.faults.length ? (sim.faults.includes('estop') ? 'stopped' : 'holding')
    : sim.calm > 0.5 ? 'hands-off' : 'normal';
  const r = (a) => a.map((v) => +v.toFixed(6));
  for (const c of clients) {
    c.ws.send(JSON.stringify({
      type: 'state', t: +sim.t.toFixed(4), position: r(sim.x), velocity: r(sim.v),
      velocity_desired: r(sim.vd), force: r(sim.f),
      command: r(sim.vd.map((v, i) => 2 * v + 0.01 * sim.hand[i])), hand: r(sim.hand),
      safety_mode: mode, faults: sim.faults, faults_active: [],
      control: !owner ? 'free' : owner === c ? 'you' : 'other', settings: sim.settings,
      stats: { periods: sim.periods, overruns: 0, ignored: c.ignored },
    }));
  }
}, 20);

server.listen(port, bind, () => {
  console.log(`serving http://${bind}:${server.address().port}/`);
});
const stop = () => { server.close(); process.exit(0); };
process.on('SIGTERM', stop);
process.on('SIGINT', stop);
if (seconds > 0) setTimeout(stop, seconds * 1000);
