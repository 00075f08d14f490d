// iadctl serve: the page. Plain JS, canvas 2D, no external resources.
// Protocol: docs/serve.md (hello, state, reply from the server; force, set, fault, reset_faults).
'use strict';
(() => {
  const K_SPRING = 150;      // virtual spring from the pointer to the handle [N/m]
  const F_MAX = 120;         // cap on the spring force's magnitude [N]
  const FZ_KEY = 60;         // W/S, PageUp/PageDown [N]
  const TZ_KEY = 8;          // Q/E [N·m]
  const SEND_HZ = 30;        // force messages per second while a force is applied
  const PLOT_SPAN = 10;      // seconds shown in the plots
  const HISTORY_MAX = 20000; // states kept in window.iad.history
  const TRAIL_SPAN = 60;     // seconds of the handle's path drawn in the top view
  const AXES = ['x', 'y', 'z', 'θ'];
  const COLORS = ['#4ea1ff', '#ff9f43', '#2fd47a', '#c77dff'];
  const C = { frame: '#5b6776', wall: '#e5484d', wallOff: '#56606c', grid: '#1f2731',
              text: '#aab4bf', bridge: '#323d4b', carriage: '#4a5768', handle: '#4ea1ff',
              arrow: '#ffd166', overlay: '#39d0c0', trail: 'rgba(78,161,255,.45)' };

  const $ = (id) => document.getElementById(id);
  const cvTop = $('top'), cvGauge = $('gauges');
  const plotCanvases = [...document.querySelectorAll('.plot canvas')];

  // ---- state exposed for the browser test ---------------------------------------------------
  const iad = (window.iad = {
    hello: null, last: null, history: [], connected: false,
    handleScreen, worldToScreen,
  });

  let ws = null;
  let readOnly = true;  // until hello says otherwise
  let dirty = true;     // redraw on the next animation frame
  const axisOn = [true, true, true, true];

  // ---- WebSocket ----------------------------------------------------------------------------
  function connect() {
    ws = new WebSocket((location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/ws');
    ws.onopen = () => { iad.connected = true; showConn(); };
    ws.onclose = () => {
      iad.connected = false; showConn(); releaseAll();
      setTimeout(connect, 1000);  // the server may come back
    };
    ws.onmessage = (ev) => {
      let m;
      try { m = JSON.parse(ev.data); } catch { return; }
      if (m.type === 'hello') onHello(m);
      else if (m.type === 'state') onState(m);
      else if (m.type === 'reply') onReply(m);
    };
  }
  function send(msg) {
    if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(msg));
  }
  function showConn() {
    const el = $('conn');
    el.textContent = iad.connected ? 'connected' : 'disconnected';
    el.className = 'conn ' + (iad.connected ? 'on' : 'off');
  }

  function onHello(h) {
    iad.hello = h;
    iad.history = [];
    iad.last = null;
    readOnly = !!h.read_only;
    $('readonly').hidden = !readOnly;
    $('hint').hidden = readOnly;
    $('device').textContent = (h.device || '?') + (readOnly ? ' · read-only' : '');
    const log = $('log');
    log.href = h.log || '/log.csv';
    log.hidden = !h.log;
    fillSelect($('controller'), h.controllers || []);
    fillSelect($('faultKind'), h.fault_kinds || []);
    if (h.fault_kinds && h.fault_kinds.length) $('faultSpec').value = h.fault_kinds[0] + '@0';
    const r = h.ranges || {};
    setRange($('payload'), r.payload || [0, 100]);
    setRange($('mass'), common(r.admittance_mass, [5, 200]));
    setRange($('damp'), common(r.admittance_damping, [0, 300]));
    for (const el of document.querySelectorAll('.controls input, .controls select, .controls button'))
      el.disabled = readOnly;
    applySettings(h.settings || {}, true);
    dirty = true;
  }

  function onState(s) {
    const hist = iad.history;
    hist.push(s);
    if (hist.length > HISTORY_MAX) hist.shift();
    iad.last = s;
    applySettings(s.settings || {}, false);
    showStatus(s);
    dirty = true;
  }

  function onReply(m) {
    const el = $('reply');
    el.textContent = `${m.for || '?'}: ${m.ok ? 'ok' : 'error'}${m.message ? ' · ' + m.message : ''}`;
    el.className = 'reply ' + (m.ok ? 'ok' : 'err');
  }

  // ---- status -------------------------------------------------------------------------------
  let shownFaults = '';
  function showStatus(s) {
    if (typeof s.payload_estimate === 'number') {
      setText($('payloadEst'), `${s.payload_estimate.toFixed(1)} kg`);
    }
    const mode = s.safety_mode || '?';
    const badge = $('mode');
    setText(badge, mode);
    setClass(badge, 'badge ' + (mode === 'normal' ? 'normal'
      : mode === 'hands-off' || mode === 'holding' ? 'warn' : 'bad'));
    const ctl = $('control');
    setText(ctl, readOnly ? 'read-only: watching'
      : s.control === 'you' ? 'you have control'
      : s.control === 'other' ? 'another client has control: watching'
      : 'free: drag to take control');
    setClass(ctl, 'control ' + (s.control || ''));
    setText($('clock'), `t = ${(+s.t || 0).toFixed(1)} s`);
    const st = s.stats || {};
    setText($('stats'), `periods ${st.periods ?? '–'} · overruns ${st.overruns ?? '–'}\nignored messages ${st.ignored ?? '–'}`);
    // the latched faults, those whose cause persists marked; active ones not latched too
    const latched = s.faults || [], active = s.faults_active || [];
    const key = latched.join() + '|' + active.join();
    if (key !== shownFaults) {
      shownFaults = key;
      const ul = $('faults');
      ul.replaceChildren();
      const names = [...latched, ...active.filter((f) => !latched.includes(f))];
      for (const f of names) {
        const li = document.createElement('li');
        const on = active.includes(f);
        li.textContent = f + (on ? ' (active)' : ' (latched)');
        li.className = on ? 'active' : 'latched';
        ul.append(li);
      }
      if (!names.length) ul.innerHTML = '<li class="muted">none latched</li>';
    }
  }
  function setText(el, t) { if (el.textContent !== t) el.textContent = t; }
  function setClass(el, c) { if (el.className !== c) el.className = c; }

  // ---- controls -----------------------------------------------------------------------------
  // A control the user touched in the last 1.5 s (or holds) is not overwritten from the state.
  const busyUntil = new Map();
  const touch = (el) => busyUntil.set(el, performance.now() + 1500);
  const busy = (el) => el.dataset.held === '1' || performance.now() < (busyUntil.get(el) || 0);

  function fillSelect(sel, items) {
    sel.replaceChildren(...items.map((v) => new Option(v, v)));
  }
  function common(ranges, fallback) {  // the range valid on both x and y
    if (!ranges || ranges.length < 2) return fallback;
    return [Math.max(ranges[0][0], ranges[1][0]), Math.min(ranges[0][1], ranges[1][1])];
  }
  function setRange(el, [lo, hi]) {
    el.min = lo; el.max = hi;
    el.step = hi - lo > 50 ? 1 : (hi - lo) / 100;
  }
  function currentSettings() {
    return (iad.last && iad.last.settings) || (iad.hello && iad.hello.settings) || {};
  }
  function applySettings(s, force) {
    const set = (el, v, show) => {
      if (v === undefined || (!force && busy(el))) return;
      if (el.type === 'checkbox') { if (el.checked !== !!v) el.checked = !!v; }
      else if (String(el.value) !== String(v)) el.value = v;
      if (show) show();
    };
    set($('controller'), s.controller);
    set($('payload'), s.payload, showSliders);
    set($('mass'), s.admittance_mass && s.admittance_mass[0], showSliders);
    set($('damp'), s.admittance_damping && s.admittance_damping[0], showSliders);
    set($('limits'), s.virtual_limits);
    if (s.virtual_limits !== undefined) limitsOn = !!s.virtual_limits;
  }
  let limitsOn = true;
  function showSliders() {
    setText($('payloadVal'), `${(+$('payload').value).toFixed(0)} kg`);
    setText($('massVal'), `${(+$('mass').value).toFixed(0)} kg`);
    setText($('dampVal'), `${(+$('damp').value).toFixed(0)} N·s/m`);
  }
  // A setting, fault or reset counts only from the controlling client: while control is free the
  // page takes it first with a force message (the current hand force, zero when not dragging);
  // while another client has it, nothing is sent.
  function sendCommand(msg) {
    if (readOnly) return;
    const ctl = iad.last && iad.last.control;
    if (ctl === 'other') {
      onReply({ for: msg.type, ok: false, message: 'another client has control: not sent' });
      return;
    }
    if (ctl !== 'you') send({ type: 'force', value: handForce() });
    send(msg);
  }
  const sendSet = (key, value) => sendCommand({ type: 'set', key, value });

  function slider(el, onCommit) {
    el.addEventListener('pointerdown', () => { el.dataset.held = '1'; touch(el); });
    const up = () => { el.dataset.held = '0'; touch(el); };
    el.addEventListener('pointerup', up);
    el.addEventListener('pointercancel', up);
    el.addEventListener('input', () => { touch(el); showSliders(); });
    el.addEventListener('change', () => { touch(el); showSliders(); onCommit(+el.value); });
  }
  slider($('payload'), (v) => sendSet('payload', v));
  // one value for x and y; z and θ keep their current values; all four numbers are sent
  slider($('mass'), (v) => {
    const m = currentSettings().admittance_mass || [v, v, v, v];
    sendSet('admittance_mass', [v, v, m[2], m[3]]);
  });
  slider($('damp'), (v) => {
    const c = currentSettings().admittance_damping || [v, v, v, v];
    sendSet('admittance_damping', [v, v, c[2], c[3]]);
  });
  $('controller').addEventListener('change', (e) => { touch(e.target); sendSet('controller', e.target.value); });
  $('limits').addEventListener('change', (e) => {
    touch(e.target); sendSet('virtual_limits', e.target.checked);
  });
  $('faultKind').addEventListener('change', (e) => { $('faultSpec').value = e.target.value + '@0'; });
  const inject = () => {
    const spec = $('faultSpec').value.trim();
    if (spec) sendCommand({ type: 'fault', spec });
  };
  $('inject').addEventListener('click', inject);
  $('faultSpec').addEventListener('keydown', (e) => { if (e.key === 'Enter') inject(); });
  $('reset').addEventListener('click', () => sendCommand({ type: 'reset_faults' }));

  // ---- overlays (paper Figs 10 to 12) -------------------------------------------------------
  // Each is anchored at the handle's position at the moment it is turned on.
  let mazeAt = null, circleAt = null, zoomBox = null, trailFrom = -Infinity;
  const handlePos = () => (iad.last ? [iad.last.position[0], iad.last.position[1]] : null);
  $('ovMaze').addEventListener('change', (e) => {
    mazeAt = e.target.checked ? handlePos() : null;
    if (mazeAt) $('ovZoom').checked = true;  // 7 cm by 6 cm: too small to see in the whole workspace
    rezoom();
  });
  $('ovCircle').addEventListener('change', (e) => { circleAt = e.target.checked ? handlePos() : null; rezoom(); });
  $('ovZoom').addEventListener('change', rezoom);
  $('clearTrail').addEventListener('click', () => { trailFrom = iad.last ? iad.last.t : -Infinity; dirty = true; });

  function mazePoints() {
    const maze = (iad.hello && iad.hello.maze) || [];
    return mazeAt ? maze.map(([x, y]) => [mazeAt[0] + x, mazeAt[1] + y]) : [];
  }
  function circleOverlay() {  // passes through the anchor, centre at +x of it (Fig. 12)
    const r = (iad.hello && iad.hello.circle_radius) || 0.25;
    return circleAt ? { cx: circleAt[0] + r, cy: circleAt[1], r } : null;
  }
  // zoom: a fixed box around the overlays (or the handle), computed when toggled, not following
  // the handle (a view that followed it would move the pointer's world position while dragging)
  function rezoom() {
    zoomBox = null;
    if ($('ovZoom').checked) {
      const pts = mazePoints();
      const c = circleOverlay();
      if (c) pts.push([c.cx - c.r, c.cy - c.r], [c.cx + c.r, c.cy + c.r]);
      const h = handlePos();
      if (!pts.length && h) pts.push([h[0] - 0.25, h[1] - 0.25], [h[0] + 0.25, h[1] + 0.25]);
      if (pts.length) {
        const xs = pts.map((p) => p[0]), ys = pts.map((p) => p[1]);
        const x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
        const pad = Math.max(0.02, 0.2 * Math.max(x1 - x0, y1 - y0));
        zoomBox = [x0 - pad, y0 - pad, x1 + pad, y1 + pad];
      }
    }
    dirty = true;
  }

  // ---- the top view's world <-> screen mapping (x to the right, y up) -----------------------
  let view = { s: 100, ox: 0, oy: 0, x0: 0, y1: 0 };
  function updateView() {
    const h = iad.hello;
    const W = cvTop.clientWidth, H = cvTop.clientHeight;
    let box;
    if (zoomBox) box = zoomBox;
    else if (h) {
      const m = 0.08;
      box = [h.travel.lower[0] - m, h.travel.lower[1] - m, h.travel.upper[0] + m, h.travel.upper[1] + m];
    } else box = [0, 0, 1, 1];
    const pad = 28;  // px for the tick labels, the legend and the readout
    const s = Math.min((W - 2 * pad) / (box[2] - box[0]), (H - 2 * pad) / (box[3] - box[1]));
    const ox = (W - s * (box[2] - box[0])) / 2, oy = (H - s * (box[3] - box[1])) / 2;
    view = { s: Math.max(s, 1e-6), ox, oy, x0: box[0], y1: box[3] };
  }
  const w2c = (x, y) => [view.ox + (x - view.x0) * view.s, view.oy + (view.y1 - y) * view.s];
  function worldToScreen(x, y) {  // client (viewport) coordinates
    const r = cvTop.getBoundingClientRect();
    const [cx, cy] = w2c(x, y);
    return { x: r.left + cx, y: r.top + cy };
  }
  function screenToWorld(clientX, clientY) {
    const r = cvTop.getBoundingClientRect();
    return { x: view.x0 + (clientX - r.left - view.ox) / view.s,
             y: view.y1 - (clientY - r.top - view.oy) / view.s };
  }
  function handleScreen() {
    return iad.last ? worldToScreen(iad.last.position[0], iad.last.position[1]) : null;
  }

  // ---- hand force: pointer spring and keys, sent at SEND_HZ ---------------------------------
  let drag = null;         // {id, cx, cy}: the pointer in client coordinates
  const keys = { up: false, down: false, ccw: false, cw: false };
  let sendTimer = null;

  function springForce() {
    if (!drag || !iad.last) return [0, 0];
    const p = screenToWorld(drag.cx, drag.cy);
    let fx = K_SPRING * (p.x - iad.last.position[0]), fy = K_SPRING * (p.y - iad.last.position[1]);
    const n = Math.hypot(fx, fy);
    if (n > F_MAX) { fx *= F_MAX / n; fy *= F_MAX / n; }
    return [fx, fy];
  }
  function handForce() {
    const [fx, fy] = springForce();
    return [fx, fy, (keys.up ? FZ_KEY : 0) - (keys.down ? FZ_KEY : 0),
      (keys.ccw ? TZ_KEY : 0) - (keys.cw ? TZ_KEY : 0)];
  }
  const applying = () => !!drag || keys.up || keys.down || keys.ccw || keys.cw;
  const mayDrive = () => !readOnly && !!iad.last && iad.last.control !== 'other';

  function tick() {  // one force message; the last one (nothing applied) is zero
    const on = applying();
    if (mayDrive()) send({ type: 'force', value: on ? handForce() : [0, 0, 0, 0] });
    if (!on) { clearInterval(sendTimer); sendTimer = null; }
    dirty = true;
  }
  function startSending() {
    if (!sendTimer) { sendTimer = setInterval(tick, 1000 / SEND_HZ); tick(); }
  }
  function releaseAll() {
    drag = null;
    for (const k in keys) keys[k] = false;
    if (sendTimer) tick();
  }

  cvTop.addEventListener('pointerdown', (e) => {
    if (e.button !== 0 || readOnly || !iad.last) return;
    cvTop.setPointerCapture(e.pointerId);  // keep the drag when the pointer leaves the canvas
    drag = { id: e.pointerId, cx: e.clientX, cy: e.clientY };
    cvTop.focus();
    e.preventDefault();
    startSending();
  });
  cvTop.addEventListener('pointermove', (e) => {
    if (drag && e.pointerId === drag.id) { drag.cx = e.clientX; drag.cy = e.clientY; dirty = true; }
  });
  const endDrag = (e) => {
    if (drag && e.pointerId === drag.id) { drag = null; tick(); }
  };
  cvTop.addEventListener('pointerup', endDrag);
  cvTop.addEventListener('pointercancel', endDrag);
  cvTop.addEventListener('lostpointercapture', endDrag);

  const KEYMAP = { pageup: 'up', w: 'up', pagedown: 'down', s: 'down', q: 'ccw', e: 'cw' };
  function onKey(e, down) {
    const k = KEYMAP[(e.key || '').toLowerCase()];
    if (!k || e.ctrlKey || e.metaKey || e.altKey) return;
    if (down && e.target.closest && e.target.closest('input, select, textarea')) return;
    e.preventDefault();
    if (keys[k] === down) return;
    keys[k] = down;
    if (down) { if (!readOnly) startSending(); } else if (sendTimer) tick();
  }
  window.addEventListener('keydown', (e) => onKey(e, true));
  window.addEventListener('keyup', (e) => onKey(e, false));
  window.addEventListener('blur', releaseAll);

  // ---- drawing ------------------------------------------------------------------------------
  function fit(cv) {  // the backing store at the device's pixel ratio; returns the context
    const dpr = window.devicePixelRatio || 1;
    const w = Math.round(cv.clientWidth * dpr), h = Math.round(cv.clientHeight * dpr);
    if (cv.width !== w || cv.height !== h) { cv.width = w; cv.height = h; }
    const g = cv.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, cv.clientWidth, cv.clientHeight);
    g.font = '11px system-ui, sans-serif';
    return g;
  }
  function niceStep(raw) {
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    const f = raw / p;
    return (f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10) * p;
  }
  function fmt(v, digits = 3) {
    if (!isFinite(v)) return String(v);
    const a = Math.abs(v);
    return a >= 100 ? v.toFixed(0) : a >= 10 ? v.toFixed(1) : v.toFixed(digits === 3 && a < 1 ? 3 : 2);
  }
  function arrow(g, x0, y0, x1, y1, color, width) {
    const a = Math.atan2(y1 - y0, x1 - x0), L = Math.hypot(x1 - x0, y1 - y0), hd = Math.min(10, L / 2);
    g.strokeStyle = g.fillStyle = color; g.lineWidth = width;
    g.beginPath(); g.moveTo(x0, y0); g.lineTo(x1 - hd * Math.cos(a), y1 - hd * Math.sin(a)); g.stroke();
    g.beginPath(); g.moveTo(x1, y1);
    g.lineTo(x1 - hd * Math.cos(a - 0.4), y1 - hd * Math.sin(a - 0.4));
    g.lineTo(x1 - hd * Math.cos(a + 0.4), y1 - hd * Math.sin(a + 0.4));
    g.closePath(); g.fill();
  }
  function rect(g, x0, y0, x1, y1) {  // world rectangle as a canvas path
    const [a, b] = w2c(x0, y1), [c, d] = w2c(x1, y0);
    g.rect(a, b, c - a, d - b);
  }
  function poly(g, pts) {
    g.beginPath();
    pts.forEach(([x, y], i) => { const [u, v] = w2c(x, y); i ? g.lineTo(u, v) : g.moveTo(u, v); });
  }

  function drawTop() {
    const g = fit(cvTop), h = iad.hello, s = iad.last;
    const W = cvTop.clientWidth, H = cvTop.clientHeight;
    updateView();
    if (!h) { g.fillStyle = C.text; g.fillText('waiting for the server…', 12, 20); return; }
    const T = h.travel, B = h.bounds;

    // grid with tick labels in metres: over the travel, or the whole canvas when zoomed
    const step = niceStep(70 / view.s);
    let [gx0, gy1] = [view.x0 - view.ox / view.s, view.y1 + view.oy / view.s];
    let [gx1, gy0] = [gx0 + W / view.s, gy1 - H / view.s];
    if (!zoomBox) [gx0, gy0, gx1, gy1] = [T.lower[0], T.lower[1], T.upper[0], T.upper[1]];
    const [cl, ct] = w2c(gx0, gy1), [cr, cb] = w2c(gx1, gy0);
    const labels = [];  // drawn last, over the gantry
    const labX = Math.min(H - 3, cb + 16), labY = Math.max(30, cl - 4), xLab = Math.min(W - 52, cr + 8);
    g.lineWidth = 1; g.strokeStyle = C.grid; g.fillStyle = '#6b7785';
    g.textAlign = 'center'; g.textBaseline = 'bottom';
    for (let x = Math.ceil(gx0 / step - 1e-9) * step; x <= gx1 + 1e-9; x += step) {
      const [u] = w2c(x, 0);
      g.beginPath(); g.moveTo(u, ct); g.lineTo(u, cb); g.stroke();
      if (u < xLab - 24) labels.push([fmt(x, 2), u, labX, 'center', 'bottom']);
    }
    g.textAlign = 'right'; g.textBaseline = 'middle';
    for (let y = Math.ceil(gy0 / step - 1e-9) * step; y <= gy1 + 1e-9; y += step) {
      const [, v] = w2c(0, y);
      g.beginPath(); g.moveTo(cl, v); g.lineTo(cr, v); g.stroke();
      if (v > 26) labels.push([fmt(y, 2), labY, v, 'right', 'middle']);
    }
    g.textAlign = 'left'; g.fillText('x [m] →', xLab, labX - 6);
    g.textAlign = 'center'; g.textBaseline = 'bottom'; g.textBaseline = 'middle'; g.fillText('y [m] ↑', Math.max(24, cl), 13);

    // the plant's end stops (travel) and the virtual walls (bounds)
    g.fillStyle = 'rgba(255,255,255,.025)';
    g.beginPath(); rect(g, T.lower[0], T.lower[1], T.upper[0], T.upper[1]); g.fill();
    g.strokeStyle = C.frame; g.lineWidth = 3; g.stroke();
    g.strokeStyle = limitsOn ? C.wall : C.wallOff; g.lineWidth = 1.5; g.setLineDash([7, 5]);
    g.beginPath(); rect(g, B.lower[0], B.lower[1], B.upper[0], B.upper[1]); g.stroke();
    g.setLineDash([]);

    // the gantry: the bridge across the y travel at x, the carriage on it (translucent, so that
    // the path and the overlays stay visible in a zoomed view)
    if (s) {
      const x = s.position[0], y = s.position[1];
      const bw = Math.max(0.08, 10 / view.s) / 2, cw = Math.max(0.16, 22 / view.s) / 2;
      g.globalAlpha = zoomBox || mazeAt || circleAt ? 0.4 : 1;
      g.fillStyle = C.bridge; g.strokeStyle = '#465365'; g.lineWidth = 1;
      g.beginPath(); rect(g, x - bw, T.lower[1], x + bw, T.upper[1]); g.fill(); g.stroke();
      g.fillStyle = C.carriage; g.strokeStyle = '#66768a';
      g.beginPath(); rect(g, x - cw, y - cw, x + cw, y + cw); g.fill(); g.stroke();
      g.globalAlpha = 1;
    }

    // overlays: maze corridor and centreline, circle
    const maze = mazePoints();
    if (maze.length > 1) {
      g.lineJoin = 'round'; g.lineCap = 'square';
      g.strokeStyle = 'rgba(57,208,192,.25)'; g.lineWidth = Math.max(2, (h.maze_width || 0.009) * view.s);
      poly(g, maze); g.stroke();
      g.strokeStyle = C.overlay; g.lineWidth = 1; g.setLineDash([3, 3]); poly(g, maze); g.stroke();
      g.setLineDash([]); g.lineCap = 'butt';
    }
    const circ = circleOverlay();
    if (circ) {
      const [u, v] = w2c(circ.cx, circ.cy);
      g.strokeStyle = C.overlay; g.lineWidth = 1.5;
      g.beginPath(); g.arc(u, v, circ.r * view.s, 0, 2 * Math.PI); g.stroke();
      g.beginPath(); g.moveTo(u - 5, v); g.lineTo(u + 5, v); g.moveTo(u, v - 5); g.lineTo(u, v + 5); g.stroke();
    }

    // the handle's path
    if (s) {
      const hist = iad.history, t0 = Math.max(trailFrom, s.t - TRAIL_SPAN);
      g.strokeStyle = C.trail; g.lineWidth = 1.5; g.lineJoin = 'round'; g.beginPath();
      let first = true;
      for (let i = lowerIndex(hist, t0); i < hist.length; i++) {
        const [u, v] = w2c(hist[i].position[0], hist[i].position[1]);
        first ? g.moveTo(u, v) : g.lineTo(u, v); first = false;
      }
      g.stroke();
    }

    if (s) {
      const [x, y] = s.position, th = s.position[3];
      // the handle: a circle of a few pixels, a line along θ (0 along +x, counter-clockwise)
      const [u, v] = w2c(x, y);
      const r = Math.min(10, Math.max(6, 0.035 * view.s)), L = Math.min(40, Math.max(r + 12, 0.12 * view.s));
      g.strokeStyle = '#e8eef5'; g.lineWidth = 2.5; g.lineCap = 'round';
      g.beginPath(); g.moveTo(u, v); g.lineTo(u + L * Math.cos(th), v - L * Math.sin(th)); g.stroke();
      g.lineCap = 'butt';
      g.fillStyle = zoomBox ? 'rgba(78,161,255,.5)' : C.handle; g.strokeStyle = '#cfe5ff'; g.lineWidth = 1.5;
      g.beginPath(); g.arc(u, v, r, 0, 2 * Math.PI); g.fill(); g.stroke();
      g.fillStyle = '#fff'; g.beginPath(); g.arc(u, v, 1.5, 0, 2 * Math.PI); g.fill();

      // the spring force: an arrow from the handle to the pointer
      if (drag) {
        const r2 = cvTop.getBoundingClientRect();
        const px = drag.cx - r2.left, py = drag.cy - r2.top;
        const [fx, fy] = springForce();
        if (Math.hypot(px - u, py - v) > 3) arrow(g, u, v, px, py, C.arrow, 2);
        g.fillStyle = C.arrow; g.font = '600 12px system-ui, sans-serif';
        const right = px >= u;  // the label beyond the arrow's head, away from the handle
        g.textAlign = right ? 'left' : 'right'; g.textBaseline = py < v ? 'bottom' : 'top';
        g.fillText(`${Math.hypot(fx, fy).toFixed(1)} N`, px + (right ? 8 : -8), py + (py < v ? -4 : 4));
      }

      // readout
      g.font = '12px ui-monospace, "DejaVu Sans Mono", monospace';
      g.fillStyle = C.text; g.textAlign = 'right'; g.textBaseline = 'middle';
      g.fillText(`x ${x.toFixed(3)}  y ${y.toFixed(3)} m   |v| ${Math.hypot(s.velocity[0], s.velocity[1]).toFixed(3)} m/s`, W - 10, 13);
    }
    g.font = '11px system-ui, sans-serif'; g.fillStyle = '#6b7785';
    for (const [t, u, v, al, bl] of labels) { g.textAlign = al; g.textBaseline = bl; g.fillText(t, u, v); }
    // legend, after the y label
    const lx = Math.max(24, cl) + 40;
    g.font = '11px system-ui, sans-serif'; g.textAlign = 'left'; g.textBaseline = 'middle';
    g.lineWidth = 3; g.strokeStyle = C.frame;
    g.beginPath(); g.moveTo(lx, 13); g.lineTo(lx + 18, 13); g.stroke();
    g.fillStyle = C.text; g.fillText('end stops', lx + 23, 13);
    g.lineWidth = 1.5; g.strokeStyle = limitsOn ? C.wall : C.wallOff; g.setLineDash([7, 5]);
    g.beginPath(); g.moveTo(lx + 85, 13); g.lineTo(lx + 110, 13); g.stroke(); g.setLineDash([]);
    g.fillText(limitsOn ? 'virtual walls' : 'virtual walls (off)', lx + 115, 13);
  }

  function drawGauges() {
    const g = fit(cvGauge), h = iad.hello, s = iad.last;
    const W = cvGauge.clientWidth, H = cvGauge.clientHeight;
    if (!h) return;
    g.textAlign = 'center'; g.textBaseline = 'top'; g.fillStyle = C.text;
    // z: a vertical gauge between the walls (the end stops beyond)
    const zl = h.bounds.lower[2], zu = h.bounds.upper[2], tl = h.travel.lower[2], tu = h.travel.upper[2];
    const top = 28, bot = Math.max(top + 60, H * 0.5), gx = W / 2;
    const zy = (z) => bot - ((z - tl) / (tu - tl)) * (bot - top);
    g.font = '600 12px system-ui, sans-serif'; g.fillText('z', gx, 8);
    g.fillStyle = '#222b36'; g.fillRect(gx - 7, zy(tu), 14, zy(tl) - zy(tu));
    g.strokeStyle = C.frame; g.lineWidth = 1; g.strokeRect(gx - 7, zy(tu), 14, zy(tl) - zy(tu));
    g.strokeStyle = limitsOn ? C.wall : C.wallOff; g.lineWidth = 2;
    for (const z of [zl, zu]) { g.beginPath(); g.moveTo(gx - 13, zy(z)); g.lineTo(gx + 13, zy(z)); g.stroke(); }
    g.font = '10px system-ui, sans-serif'; g.fillStyle = '#6b7785'; g.textAlign = 'left'; g.textBaseline = 'middle';
    g.fillText(fmt(zu, 2), gx + 16, zy(zu)); g.fillText(fmt(zl, 2), gx + 16, zy(zl));
    if (s) {
      const z = s.position[2], v = zy(Math.min(tu, Math.max(tl, z)));
      g.fillStyle = COLORS[2];
      g.beginPath(); g.moveTo(gx - 8, v); g.lineTo(gx - 18, v - 6); g.lineTo(gx - 18, v + 6); g.fill();
      g.fillRect(gx - 7, v - 1.5, 14, 3);
      g.font = '12px ui-monospace, monospace'; g.textAlign = 'center'; g.textBaseline = 'top'; g.fillStyle = C.text;
      g.fillText(`${z.toFixed(3)} m`, gx, bot + 6);
      if (keys.up || keys.down) { g.fillStyle = C.arrow; g.fillText(`fz ${keys.up ? '+' : '−'}${FZ_KEY} N`, gx, bot + 21); }
    }
    // θ: a dial, the walls as red ticks, 0 along +x, counter-clockwise positive
    const R = Math.min(W / 2 - 14, 42), cx = W / 2, cy = Math.min(H - R - 38, bot + 58 + R);
    g.fillStyle = C.text; g.font = '600 12px system-ui, sans-serif'; g.textBaseline = 'bottom';
    g.fillText('θ', cx, cy - R - 6);
    g.strokeStyle = C.frame; g.lineWidth = 1;
    g.beginPath(); g.arc(cx, cy, R, 0, 2 * Math.PI); g.stroke();
    g.strokeStyle = limitsOn ? C.wall : C.wallOff; g.lineWidth = 3;
    g.beginPath(); g.arc(cx, cy, R, -h.bounds.upper[3], -h.bounds.lower[3]); g.stroke();
    if (s) {
      const th = s.position[3];
      g.strokeStyle = COLORS[3]; g.lineWidth = 2.5; g.lineCap = 'round';
      g.beginPath(); g.moveTo(cx, cy); g.lineTo(cx + (R - 4) * Math.cos(th), cy - (R - 4) * Math.sin(th)); g.stroke();
      g.lineCap = 'butt';
      g.fillStyle = C.text; g.font = '12px ui-monospace, monospace'; g.textBaseline = 'top';
      g.fillText(`${(th * 180 / Math.PI).toFixed(1)}°`, cx, cy + R + 6);
      if (keys.ccw || keys.cw) { g.fillStyle = C.arrow; g.fillText(`τ ${keys.ccw ? '+' : '−'}${TZ_KEY} N·m`, cx, cy + R + 21); }
    }
  }

  function lowerIndex(hist, t) {  // first state with hist[i].t >= t (the history is in time order)
    let lo = 0, hi = hist.length;
    while (lo < hi) { const mid = (lo + hi) >> 1; if (hist[mid].t < t) lo = mid + 1; else hi = mid; }
    return lo;
  }

  function drawPlot(cv) {
    const g = fit(cv), W = cv.clientWidth, H = cv.clientHeight, key = cv.dataset.key;
    const hist = iad.history, s = iad.last;
    const L = 48, R = 8, Tp = 18, Bt = 6;  // margins
    g.fillStyle = C.text; g.font = '600 12px system-ui, sans-serif'; g.textBaseline = 'top'; g.textAlign = 'left';
    g.fillText(cv.dataset.name, 8, 3);
    g.font = '11px system-ui, sans-serif'; g.fillStyle = '#6b7785';
    g.fillText(cv.dataset.unit, 8 + g.measureText(cv.dataset.name).width * 1.1 + 8, 4);
    if (!s) return;
    const t1 = s.t, t0 = t1 - PLOT_SPAN, i0 = Math.max(0, lowerIndex(hist, t0) - 1);
    let lo = 0, hi = 0;
    for (let i = i0; i < hist.length; i++) {
      const a = hist[i][key];
      if (!a) continue;
      for (let k = 0; k < 4; k++) if (axisOn[k] && Number.isFinite(a[k])) { lo = Math.min(lo, a[k]); hi = Math.max(hi, a[k]); }
    }
    const minSpan = key === 'force' || key === 'command' ? 1 : 0.05;
    if (hi - lo < minSpan) { const m = (hi + lo) / 2; lo = Math.min(0, m - minSpan / 2); hi = Math.max(0, lo + minSpan); }
    const pad = 0.08 * (hi - lo); lo -= pad; hi += pad;
    const px = (t) => L + ((t - t0) / PLOT_SPAN) * (W - L - R);
    const py = (v) => Tp + ((hi - v) / (hi - lo)) * (H - Tp - Bt);
    // frame, a vertical line every 2 s, the zero line, the scale
    g.strokeStyle = C.grid; g.lineWidth = 1;
    g.strokeRect(L, Tp, W - L - R, H - Tp - Bt);
    for (let t = Math.ceil(t0 / 2) * 2; t < t1; t += 2) { g.beginPath(); g.moveTo(px(t), Tp); g.lineTo(px(t), H - Bt); g.stroke(); }
    g.strokeStyle = '#4a5563'; g.setLineDash([4, 3]);
    g.beginPath(); g.moveTo(L, py(0)); g.lineTo(W - R, py(0)); g.stroke(); g.setLineDash([]);
    g.fillStyle = '#8793a1'; g.textAlign = 'right'; g.font = '10px ui-monospace, monospace';
    g.textBaseline = 'top'; g.fillText(fmt(hi), L - 4, Tp);
    g.textBaseline = 'middle';
    if (py(0) - Tp > 16 && H - Bt - py(0) > 16) g.fillText('0', L - 4, py(0));
    g.textBaseline = 'bottom'; g.fillText(fmt(lo), L - 4, H - Bt);
    g.textAlign = 'right'; g.textBaseline = 'top'; g.fillText(`${PLOT_SPAN} s`, W - R - 2, 4);
    // the lines
    g.save(); g.beginPath(); g.rect(L, Tp, W - L - R, H - Tp - Bt); g.clip();
    g.lineWidth = 1.4; g.lineJoin = 'round';
    for (let k = 0; k < 4; k++) {
      if (!axisOn[k]) continue;
      g.strokeStyle = COLORS[k]; g.beginPath();
      let pen = false;
      for (let i = i0; i < hist.length; i++) {
        const a = hist[i][key], v = a && a[k];
        if (!Number.isFinite(v)) { pen = false; continue; }
        pen ? g.lineTo(px(hist[i].t), py(v)) : g.moveTo(px(hist[i].t), py(v));
        pen = true;
      }
      g.stroke();
    }
    g.restore();
  }

  // the legend: one checkbox per axis, shared by the four plots
  AXES.forEach((name, k) => {
    const lab = document.createElement('label');
    lab.innerHTML = `<input type="checkbox" checked><i style="background:${COLORS[k]}"></i>${name}`;
    lab.firstChild.addEventListener('change', (e) => { axisOn[k] = e.target.checked; dirty = true; });
    $('legend').append(lab);
  });

  // Redraws at most 30 times a second (the plots 10 times): the page shares the machine with the
  // real-time loop when both run on one computer.
  let lastTop = 0, lastPlots = 0;
  function frame(now) {
    if (dirty && now - lastTop >= 1000 / 30 - 2) {
      dirty = false;
      lastTop = now;
      drawTop();
      drawGauges();
      if (now - lastPlots >= 100 - 2) { lastPlots = now; plotCanvases.forEach(drawPlot); }
      else dirty = true;  // the plots are still due
    }
    requestAnimationFrame(frame);
  }
  new ResizeObserver(() => { dirty = true; }).observe(document.body);
  showSliders();
  connect();
  requestAnimationFrame(frame);
})();
