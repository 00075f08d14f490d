// Browser test of `iadctl serve`: starts the server, drives the page in headless Chromium through
// playwright-core and checks the device's motion from the states the page received.
//
//   node tests/web/browser_test.mjs [IADCTL [SCREENSHOT]]
//   env: IADCTL (the binary, or tests/web/mock_server.mjs: a .mjs/.js is run with node),
//        SCREENSHOT (default docs/figures/serve.png), CHROMIUM (default /usr/bin/chromium),
//        SERVE_ARGS: more arguments for `serve`, split at spaces (e.g. "--config F"),
//        NODE_PATH: a node_modules folder that has playwright-core (scripts/test-web sets it).
import { spawn } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(import.meta.url);  // resolves through NODE_PATH too
const { chromium } = require('playwright-core');

const binary = process.argv[2] || process.env.IADCTL;
const screenshot = path.resolve(process.argv[3] || process.env.SCREENSHOT ||
                                path.join(here, '../../docs/figures/serve.png'));
if (!binary) {
  console.error('usage: browser_test.mjs IADCTL [SCREENSHOT] (or env IADCTL)');
  process.exit(2);
}

const GLOBAL_TIMEOUT = 90_000;
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
let server = null, browser = null, serverGone = null;
let serverOut = '';  // everything the server printed: its report at the end
class Failure extends Error {}  // a failed check: its message, no stack

function killServer() {
  if (server && server.exitCode === null && server.signalCode === null) server.kill('SIGTERM');
}
const watchdog = setTimeout(() => {
  console.error(`FAIL: the test took more than ${GLOBAL_TIMEOUT / 1000} s`);
  killServer();
  if (browser) browser.process()?.kill('SIGKILL');
  process.exit(1);
}, GLOBAL_TIMEOUT);

// spawns the server and resolves with its URL once it prints "serving http://HOST:PORT/"
function startServer() {
  const out = path.join(os.tmpdir(), 'serve_test.csv');
  const args = ['serve', '--port', '0', '--seconds', '120', '--out', out,
                ...(process.env.SERVE_ARGS || '').split(' ').filter(Boolean)];
  const script = /\.(mjs|cjs|js)$/.test(binary);
  server = spawn(script ? process.execPath : binary, script ? [binary, ...args] : args,
                 { stdio: ['ignore', 'pipe', 'pipe'] });
  server.stderr.on('data', (d) => process.stderr.write(`[server] ${d}`));
  return new Promise((resolve, reject) => {
    let buf = '';
    const timer = setTimeout(() => reject(new Failure('the server printed no "serving" line in 20 s')), 20_000);
    server.on('error', (e) => { clearTimeout(timer); reject(new Failure(`cannot start ${binary}: ${e.message}`)); });
    server.on('exit', (code, sig) => { clearTimeout(timer); reject(new Failure(`the server exited (${code ?? sig}) before serving`)); });
    server.stdout.on('data', (d) => {
      serverOut += d;
      buf += d;
      const m = buf.match(/serving (http:\/\/\S+\/)/);
      if (m) {
        clearTimeout(timer);
        server.on('exit', (code, sig) => { serverGone = `the server exited (${code ?? sig}) during the test`; });
        resolve(m[1]);
      }
    });
  });
}

const check = (ok, msg) => { if (!ok) throw new Failure(msg); };

// A loaded machine's overruns latched `overrun` among `faults` (the states' latched faults): the
// device was stopped by it, and the test asserts that stop instead of the motion: nothing else
// latched, no state after it in normal or hands-off; it prints the overruns.
function stoppedByOverrun(what, states) {
  const at = states.findIndex((s) => (s.faults || []).includes('overrun'));
  if (at < 0) return false;
  const others = [...new Set(states.flatMap((s) => s.faults || []))].filter((f) => f !== 'overrun');
  check(others.length === 0, `${what}: latched besides the overrun: ${others.join(', ')}`);
  const moving = states.slice(at).filter((s) => s.safety_mode === 'normal' || s.safety_mode === 'hands-off');
  check(moving.length === 0, `${what}: ${moving.length} states in normal or hands-off after the overrun latched`);
  const last = states[states.length - 1];
  console.log(`   loaded machine: ${last.stats?.overruns} overruns in ${last.stats?.periods} periods ` +
              `latched overrun during the ${what}; asserting the stop, not the motion`);
  return true;
}

// The drag: keeps the mouse `ahead` metres toward +x of the newest handle position, re-targeted
// every 100 ms, for `ms`; the button is pressed at the handle first (unless already down).
async function dragAhead(page, ms, ahead, press) {
  const vw = page.viewportSize().width;
  const target = async () => page.evaluate((a) => {
    const p = window.iad.last.position;
    return window.iad.worldToScreen(p[0] + a, p[1]);
  }, ahead);
  if (press) {
    const h = await page.evaluate(() => window.iad.handleScreen());
    await page.mouse.move(h.x, h.y);
    await page.mouse.down();
    const t = await target();
    await page.mouse.move(Math.min(t.x, vw - 2), t.y, { steps: 10 });
  }
  const end = Date.now() + ms;
  while (Date.now() < end) {
    await sleep(100);
    check(!serverGone, serverGone);
    const t = await target();
    await page.mouse.move(Math.min(t.x, vw - 2), t.y, { steps: 2 });
  }
}

async function main() {
  const url = await startServer();
  console.log(`server: ${url}`);
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true, args: ['--no-sandbox'],
  });
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') pageErrors.push(m.text()); });

  // a) the page loads, gets hello and states
  await page.goto(url);
  await page.waitForFunction(() => window.iad && window.iad.connected && window.iad.hello &&
                                   window.iad.history.length > 2, null, { timeout: 15_000 });
  const hello = await page.evaluate(() => window.iad.hello);
  check(!hello.read_only, 'the server says read_only: the test needs a device it can drive');
  console.log(`a) page loaded: device ${hello.device}, controllers ${hello.controllers.join(', ')}`);
  // faults latched before the test began (e.g. overruns while the browser started): reset through
  // the page's button, which must be granted
  await sleep(1000);
  const early = await page.evaluate(() => window.iad.last.faults || []);
  if (early.length) {
    await page.click('#reset');
    await page.waitForFunction(() => /^reset_faults: ok/.test(document.getElementById('reply').textContent) &&
      !(window.iad.last.faults || []).length, null, { timeout: 5000 })
      .catch(async () => {
        const r = await page.textContent('#reply'), f = await page.evaluate(() => window.iad.last.faults);
        throw new Failure(`faults latched at the start (${early.join(', ')}) and not reset: reply "${r}", faults ${f}`);
      });
    console.log(`   faults latched at the start: ${early.join(', ')}; reset through the page`);
  }

  // b) drag 0.5 m ahead toward +x for 3 s
  const n0 = await page.evaluate(() => window.iad.history.length);
  await dragAhead(page, 3000, 0.5, true);
  await page.mouse.up();
  await sleep(300);
  const b = await page.evaluate((n0) => {
    const h = window.iad.history.slice(n0);
    return { x0: h[0].position[0], x1: h[h.length - 1].position[0], n: h.length, states: h,
             you: h.filter((s) => s.control === 'you').length,
             other: h.filter((s) => s.control === 'other').length,
             modes: [...new Set(h.map((s) => s.safety_mode))], faults: [...new Set(h.flatMap((s) => s.faults || []))] };
  }, n0);
  const travel = b.x1 - b.x0;
  console.log(`b) drag: x ${b.x0.toFixed(3)} -> ${b.x1.toFixed(3)} m (travel ${travel.toFixed(3)} m), ` +
              `${b.n} states, control "you" in ${b.you}`);
  const dragStopped = stoppedByOverrun('drag', b.states);
  check(dragStopped || travel > 0.2, `the drag moved x by ${travel.toFixed(3)} m, not more than 0.2 m ` +
        `(safety modes seen: ${b.modes.join(', ')}; faults: ${b.faults.join(', ') || 'none'})`);
  check(b.you > b.n / 2 && b.other === 0, `control was not "you" during the drag (${b.you} of ${b.n} states, ${b.other} "other")`);

  // c) the wall: keep pushing toward +x beyond bounds.upper[0] for 8 s
  const n1 = await page.evaluate(() => window.iad.history.length);
  await dragAhead(page, 8000, 0.5, true);
  const wall = hello.bounds.upper[0], tol = hello.bound_tolerance[0];
  const cw = await page.evaluate((n1) => {
    const h = window.iad.history.slice(n1);
    return { xmax: Math.max(...h.map((s) => s.position[0])), states: h, modes: [...new Set(h.map((s) => s.safety_mode))],
             faults: [...new Set(h.flatMap((s) => s.faults || []))], overruns: h[h.length - 1].stats?.overruns };
  }, n1);
  const xmax = cw.xmax;
  console.log(`c) wall: x_max ${xmax.toFixed(4)} m against bounds.upper[0] ${wall} m ` +
              `(closest approach ${(wall - xmax).toFixed(4)} m, tolerance ${tol} m)`);
  const wallStopped = dragStopped || stoppedByOverrun('push against the wall', cw.states);
  check(wallStopped || wall - xmax < 0.3, `the device stayed ${(wall - xmax).toFixed(3)} m from the wall (not within 0.3 m; ` +
        `safety modes seen: ${cw.modes.join(', ')}; faults: ${cw.faults.join(', ') || 'none'}; overruns ${cw.overruns})`);

  // d) the screenshot, with the button still down so that the spring arrow shows
  fs.mkdirSync(path.dirname(screenshot), { recursive: true });
  await page.screenshot({ path: screenshot });
  console.log(`d) screenshot: ${screenshot}`);

  // e) a setting through the page's controls, while the drag keeps control: the damping slider,
  //    acknowledged and applied
  const damp = await page.evaluate(() => {
    const el = document.getElementById('damp');
    const v = Math.round((+el.min + +el.max) / 3);
    el.value = v;
    el.dispatchEvent(new Event('input'));
    el.dispatchEvent(new Event('change'));
    return v;
  });
  await page.waitForFunction((v) => /^set: ok/.test(document.getElementById('reply').textContent) &&
    window.iad.last.settings.admittance_damping[0] === v &&
    window.iad.last.settings.admittance_damping[1] === v, damp, { timeout: 5000 })
    .catch(() => { throw new Failure(`the damping ${damp} was not acknowledged or applied`); });
  console.log(`e) damping set to ${damp} N·s/m through the slider: reply ok, state.settings has it`);
  await page.mouse.up();
  await sleep(300);

  // every state of the run: the speed limits and the wall
  const all = await page.evaluate(() => {
    const h = window.iad.history, v = window.iad.hello;
    let xmax = -Infinity, peak = [0, 0, 0, 0], worst = null;
    for (const s of h) {
      xmax = Math.max(xmax, s.position[0]);
      for (let k = 0; k < 4; k++) {
        const a = Math.abs(s.velocity[k]);
        if (a > peak[k]) peak[k] = a;
        if (!(a <= v.velocity_max[k] * 1.05) && !worst) worst = { t: s.t, k, v: s.velocity[k] };
      }
    }
    return { xmax, peak, worst, n: h.length };
  });
  console.log(`   all ${all.n} states: peak |v| x ${all.peak[0].toFixed(3)}, y ${all.peak[1].toFixed(3)}, ` +
              `z ${all.peak[2].toFixed(3)}, θ ${all.peak[3].toFixed(3)} (velocity_max ${hello.velocity_max.join(', ')}); ` +
              `x_max ${all.xmax.toFixed(4)} m (wall + tolerance ${(wall + tol).toFixed(3)} m)`);
  check(!all.worst, all.worst && `|velocity| beyond velocity_max·1.05 on axis ${hello.axes[all.worst.k]}: ` +
        `${all.worst.v} at t=${all.worst.t}`);
  check(all.xmax <= wall + tol, `x reached ${all.xmax.toFixed(4)} m, beyond the wall ${wall} + ${tol} m`);

  check(!serverGone, serverGone);
  check(pageErrors.length === 0, `the page reported errors: ${pageErrors.join(' | ')}`);
  console.log('browser_test: 1 passed, 0 failed');
}

let code = 0;
try {
  await main();
} catch (e) {
  console.error(`FAIL: ${e instanceof Failure ? e.message : e.stack || e}`);
  console.log('browser_test: 0 passed, 1 failed');
  code = 1;
} finally {
  if (browser) await browser.close().catch(() => {});
  // the server's own report (timing, realtime granted, safety) once it has stopped
  if (server && server.exitCode === null && server.signalCode === null) {
    const gone = new Promise((r) => server.on('exit', r));
    killServer();
    await Promise.race([gone, sleep(10_000)]);
  }
  for (const line of serverOut.split('\n').filter((l) => l && !l.startsWith('serving')))
    console.log(`[server] ${line}`);
  clearTimeout(watchdog);
}
process.exit(code);
