// The page of `chaingrasp view`: controls in, the command line's report and picture out.
// Every change is sent, debounced, as the query of /api/analyze and /api/svg; an answer to an
// older query is dropped, so the page always shows the latest settings.
(function () {
  'use strict';
  const P = window.ChaingraspPicture;
  const $ = (selector) => document.querySelector(selector);
  const PALETTE = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2',
    '#7f7f7f', '#bcbd22', '#17becf'];
  const DEFAULTS = {
    mu: '0.5', seed: '1', objective: 'regions', rule: 'primitive', covered: 'exclude',
  };
  const DEBOUNCE_MS = 150;

  // What the page shows, and what the tests read.
  const view = {
    model: null,
    report: null,
    reportText: '',
    svgText: '',
    boundary: null,
    grasp: [], // the contacts shown: the analysis's, with any moved by a click
    moved: new Set(),
    check: null,
    appliedQuery: null,
    pendingQuery: null,
    seq: 0,
    checkSeq: 0,
    timer: 0,
    inFlight: 0,
    touched: new Set(), // the joints the query sets: moved by hand, or chosen to drive
    setValues: {}, // the value the query gives each of them
    // On a closed chain, the loop's joints: as many of them drive as the mechanism has degrees
    // of freedom (`drivers`, oldest first); the others are solved, and their sliders follow the
    // report. So the page never sets more loop joints than the DOF.
    loopJoints: new Set(),
    dof: 0,
    drivers: [],
    idle: () => view.timer === 0 && view.inFlight === 0,
  };
  window.chaingraspView = view;

  function setState(s) {
    document.body.dataset.state = s;
  }

  function showError(message) {
    const e = $('[data-role=error]');
    e.textContent = message;
    e.hidden = !message;
  }

  // Under an error the picture and the table are of the last settings that worked, not of the
  // controls: they are dimmed and say so.
  function markStale(stale) {
    for (const el of [$('#picture'), $('#contacts'), $('[data-role=summary]')]) {
      el.classList.toggle('stale', stale);
    }
    $('[data-role=stale]').hidden = !stale;
  }

  function sliders() {
    return Array.from(document.querySelectorAll('input[type=range][data-joint]'));
  }

  // The query of the controls: only what differs from the command line's defaults.
  function query() {
    const q = new URLSearchParams();
    for (const key of Object.keys(DEFAULTS)) {
      const v = $('#' + key).value.trim();
      if (v !== DEFAULTS[key]) q.append(key, v);
    }
    const floor = $('#floor').value.trim();
    if ($('#floor-kind').value === 'absolute') q.append('min_quality', floor);
    else if (floor !== '1') q.append('min_quality_ratio', floor);
    appendJoints(q);
    return q;
  }

  function appendJoints(q) {
    for (const s of sliders()) {
      const name = s.dataset.joint;
      if (view.touched.has(name)) q.append('joint', name + '=' + view.setValues[name]);
    }
    return q;
  }

  // The command line that writes the same report.
  function commandLine(q) {
    const words = ['chaingrasp', 'analyze', view.model ? view.model.source || 'MODEL.urdf' : ''];
    for (const [k, v] of q) words.push('--' + k.replace(/_/g, '-'), v);
    words.push('--json', 'report.json', '--svg', 'picture.svg');
    return words.join(' ');
  }

  async function fetchText(url, signal) {
    const r = await fetch(url, { signal: signal });
    const text = await r.text();
    if (!r.ok) {
      let message = '';
      try {
        message = JSON.parse(text).error;
      } catch (_) {
        message = text;
      }
      throw new Error(message || 'HTTP ' + r.status);
    }
    return text;
  }

  function schedule() {
    clearTimeout(view.timer);
    view.pendingQuery = query().toString();
    setState('busy');
    view.timer = setTimeout(() => {
      view.timer = 0;
      recompute();
    }, DEBOUNCE_MS);
  }

  let controller = null;
  async function recompute() {
    const my = ++view.seq;
    if (controller) controller.abort();
    controller = new AbortController();
    const signal = controller.signal;
    const q = query();
    view.pendingQuery = q.toString();
    $('[data-role=status]').textContent = 'computing…';
    view.inFlight++;
    try {
      // The report first: the picture of the same query is then the server's cached analysis.
      const reportText = await fetchText('/api/analyze?' + q, signal);
      const svgText = await fetchText('/api/svg?' + q, signal);
      const boundary = await fetchText('/api/boundary?' + appendJoints(new URLSearchParams()),
        signal);
      if (my !== view.seq) return;
      apply(q, reportText, svgText, JSON.parse(boundary));
      showError('');
      markStale(false);
      setState('ready');
    } catch (e) {
      if (my !== view.seq || e.name === 'AbortError') return;
      showError(e.message);
      markStale(!!view.report);
      setState('error');
    } finally {
      view.inFlight--;
      if (my === view.seq) $('[data-role=status]').textContent = '';
    }
  }

  function apply(q, reportText, svgText, boundary) {
    const report = JSON.parse(reportText);
    view.report = report;
    view.reportText = reportText;
    view.svgText = svgText;
    view.boundary = boundary;
    view.grasp = report.grasp.contacts.map((c) => Object.assign({}, c));
    view.moved = new Set();
    view.check = null;
    view.appliedQuery = q.toString();
    const doc = new DOMParser().parseFromString(svgText, 'image/svg+xml');
    const picture = $('#picture');
    picture.replaceChildren(document.importNode(doc.documentElement, true));
    picture.dataset.query = view.appliedQuery;
    const quality = $('[data-role=quality]');
    if (report.grasp.force_closure && report.grasp.quality !== null) {
      quality.textContent = 'Q = ' + report.grasp.quality.toFixed(6);
      quality.dataset.value = String(report.grasp.quality);
    } else {
      quality.textContent = 'no force-closure grasp found';
      quality.dataset.value = '';
    }
    const weakest = (report.icrs || []).find((r) => r.weakest);
    $('[data-role=weakest]').textContent = weakest ? P.weakestText(weakest, report.icrs)
      : report.grasp.force_closure ? 'no regions at this floor' : '';
    $('[data-role=check]').textContent =
      'Click the outline of a body to move its contact nearest along the outline there: the ' +
      'moved grasp is decided by hull and by LP.';
    $('[data-role=check]').removeAttribute('data-hull');
    $('[data-role=check]').removeAttribute('data-lp');
    $('[data-role=command]').textContent = commandLine(q);
    followSolved(report.model.configuration);
    drawTable();
  }

  // Every slider the query does not set shows the value the analysis solved it to.
  function followSolved(configuration) {
    for (const s of sliders()) {
      const name = s.dataset.joint;
      if (view.touched.has(name) || !(name in configuration)) continue;
      s.value = String(configuration[name]);
      s.dataset.value = String(configuration[name]);
      s.showValue(configuration[name]);
    }
  }

  function cell(row, text) {
    const td = document.createElement('td');
    td.textContent = text;
    row.append(td);
    return td;
  }

  function drawTable() {
    const body = $('#contacts tbody');
    body.replaceChildren();
    const icrs = view.report.icrs || [];
    view.grasp.forEach((c, k) => {
      const row = document.createElement('tr');
      row.dataset.contact = String(k);
      row.dataset.body = c.body;
      row.dataset.index = String(c.index);
      const r = view.moved.has(k) ? null : icrs[k];
      if (r && r.weakest) row.classList.add('weakest');
      if (view.moved.has(k)) row.classList.add('moved');
      const first = cell(row, 'c' + (k + 1));
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = PALETTE[k % PALETTE.length];
      first.prepend(swatch);
      cell(row, c.body);
      cell(row, String(c.index));
      cell(row, '(' + c.point[0].toFixed(4) + ', ' + c.point[1].toFixed(4) + ')');
      cell(row, r ? String(r.indices.length) : view.moved.has(k) ? 'moved' : '-');
      cell(row, r ? r.arc_length.toFixed(5) : '-');
      cell(row, r ? (100 * r.boundary_fraction).toFixed(2) + '%' : '-');
      body.append(row);
    });
  }

  // Where the picture's panel k draws the model, from its contact dots.
  function fitOf(svg, k) {
    const panels = P.panels(svg);
    const final = k === panels.length - 1;
    const contacts = final ? view.report.grasp.contacts : view.report.grasp.initial_contacts;
    return contacts ? P.panelFit(panels[k], contacts.map((c) => c.point)) : null;
  }

  // A click on the outline moves a contact there (see contactToMove).
  function onClick(ev) {
    const svg = $('#picture svg');
    if (!svg || !view.report || !view.boundary) return;
    const p = P.svgPoint(svg, ev.clientX, ev.clientY);
    const k = p ? P.panelAt(P.panels(svg), p) : -1;
    const fit = k >= 0 ? fitOf(svg, k) : null;
    if (!fit) return;
    const m = P.toModel(fit, p);
    let best = null;
    for (const b of view.boundary.bodies) {
      b.points.forEach((q, i) => {
        const d = Math.hypot(q[0] - m[0], q[1] - m[1]);
        if (!best || d < best.d) best = { body: b.name, index: i, point: q, d: d };
      });
    }
    if (!best || best.d * fit.a > 14) {
      $('[data-role=check]').textContent = 'That is not on the outline of a body: click nearer it.';
      return;
    }
    moveNearest(best);
  }

  // How far apart points i and j of a body are along its outline (the shorter way round their
  // loop); Infinity when they lie on different loops.
  function alongOutline(body, i, j) {
    if (!body || !body.loop || body.loop[i] !== body.loop[j]) return Infinity;
    const d = Math.abs(body.arc[i] - body.arc[j]);
    return Math.min(d, body.loop_lengths[body.loop[i]] - d);
  }

  // The contact a click at `target` moves: of the contacts on the clicked body, the nearest
  // along its outline, so that a click on one face of a thin body never pulls a contact across
  // from the opposite face; a contact on another loop of the body only when none shares the
  // clicked loop; the nearest in the plane only when the body has no contact.
  function contactToMove(target) {
    const body = view.boundary.bodies.find((b) => b.name === target.body);
    const straight = (c) => Math.hypot(c.point[0] - target.point[0], c.point[1] - target.point[1]);
    let best = -1, key = null;
    view.grasp.forEach((c, i) => {
      const same = c.body === target.body;
      const along = same ? alongOutline(body, c.index, target.index) : Infinity;
      const k = [same ? 0 : 1, along, straight(c)];
      if (!key || k[0] < key[0] || (k[0] === key[0] && (k[1] < key[1] ||
        (k[1] === key[1] && k[2] < key[2])))) {
        key = k;
        best = i;
      }
    });
    return best;
  }

  function moveNearest(target) {
    const k = contactToMove(target);
    if (k < 0) return;
    view.grasp[k] = { body: target.body, index: target.index, point: target.point };
    view.moved.add(k);
    drawTable();
    drawMoves();
    runCheck();
  }

  // Each moved contact: its old dot faded, a ring at its new place, a dashed line between.
  function drawMoves() {
    const svg = $('#picture svg');
    const panels = P.panels(svg);
    const last = panels.length - 1;
    const fit = fitOf(svg, last);
    if (!fit) return;
    const ns = 'http://www.w3.org/2000/svg';
    let g = panels[last].querySelector('g.moves');
    if (!g) {
      g = document.createElementNS(ns, 'g');
      g.setAttribute('class', 'moves');
      panels[last].append(g);
    }
    g.replaceChildren();
    const dots = panels[last].querySelectorAll('g.contacts > circle');
    for (const k of view.moved) {
      const dot = dots[k];
      const [x, y] = P.toPixel(fit, view.grasp[k].point);
      const r = dot ? +dot.getAttribute('r') : 5;
      if (dot) {
        dot.setAttribute('opacity', '0.3');
        const line = document.createElementNS(ns, 'line');
        line.setAttribute('x1', dot.getAttribute('cx'));
        line.setAttribute('y1', dot.getAttribute('cy'));
        line.setAttribute('x2', x);
        line.setAttribute('y2', y);
        line.setAttribute('stroke', '#000');
        line.setAttribute('stroke-dasharray', '4 3');
        g.append(line);
      }
      const ring = document.createElementNS(ns, 'circle');
      ring.setAttribute('cx', x);
      ring.setAttribute('cy', y);
      ring.setAttribute('r', 1.4 * r);
      ring.setAttribute('fill', PALETTE[k % PALETTE.length]);
      ring.setAttribute('stroke', '#000');
      ring.setAttribute('stroke-width', '2');
      ring.setAttribute('class', 'moved');
      g.append(ring);
    }
  }

  async function runCheck() {
    const my = ++view.checkSeq;
    const seq = view.seq;
    const q = new URLSearchParams();
    for (const c of view.grasp) q.append('contact', c.body + ':' + c.index);
    for (const key of ['mu', 'covered']) {
      const v = $('#' + key).value.trim();
      if (v !== DEFAULTS[key]) q.append(key, v);
    }
    appendJoints(q);
    const out = $('[data-role=check]');
    out.textContent = 'deciding the moved grasp…';
    view.inFlight++;
    try {
      const text = await fetchText('/api/check?' + q);
      if (my !== view.checkSeq || seq !== view.seq) return;
      showCheck(JSON.parse(text));
    } catch (e) {
      if (my !== view.checkSeq || seq !== view.seq) return;
      out.textContent = '';
      showError(e.message);
    } finally {
      view.inFlight--;
    }
  }

  function verdict(parent, label, v, detail) {
    parent.append(label + ' ');
    const s = document.createElement('span');
    s.className = v;
    s.textContent = v === 'fc' ? 'force closure' : v === 'not_fc' ? 'not force closure' : v;
    parent.append(s, detail);
  }

  function showCheck(r) {
    view.check = r;
    const out = $('[data-role=check]');
    out.replaceChildren();
    const names = view.grasp.map((c) => c.body + ':' + c.index).join(' ');
    out.append('Moved grasp ' + names + ': ');
    const h = r.grasp.hull, lp = r.grasp.lp;
    verdict(out, 'hull', h.verdict,
      h.quality !== null ? ' (distance to the closest facet ' + h.quality.toFixed(6) + ')' : '');
    out.append('; ');
    verdict(out, 'LP', lp.verdict, lp.margin !== null ? ' (margin ' + lp.margin.toExponential(3) +
      ')' : '');
    out.append(lp.agrees_with_hull ? '; they agree.' : '; they DISAGREE.');
    out.dataset.hull = h.verdict;
    out.dataset.lp = lp.verdict;
  }

  // Hovering a region names its contact, its arc length and its share.
  function onMove(ev) {
    const tip = $('[data-role=hover]');
    const svg = $('#picture svg');
    let hit = null;
    if (svg && view.report && view.report.icrs) {
      const p = P.svgPoint(svg, ev.clientX, ev.clientY);
      const panels = P.panels(svg);
      const fit = p && P.panelAt(panels, p) === panels.length - 1 ? fitOf(svg, panels.length - 1)
        : null;
      if (fit) hit = P.regionAt(fit, view.report.icrs, P.toModel(fit, p), 8);
    }
    document.querySelectorAll('#contacts tr.hovered').forEach((r) => r.classList.remove('hovered'));
    if (!hit) {
      tip.hidden = true;
      return;
    }
    const r = view.report.icrs[hit.region];
    tip.textContent = P.regionText(r);
    P.placeTip(tip, $('.view'), ev.clientX, ev.clientY);
    const row = document.querySelector('#contacts tr[data-contact="' + r.contact + '"]');
    if (row) row.classList.add('hovered');
  }

  function download(name, type, text) {
    if (!text) return;
    const a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([text], { type: type }));
    a.download = name;
    document.body.append(a);
    a.click();
    setTimeout(() => {
      URL.revokeObjectURL(a.href);
      a.remove();
    }, 1000);
  }

  // Makes joint `name` one that drives its loop, at `value` (the value it was last solved to,
  // so that the pose does not jump), and lets go of the longest-driving one past the DOF.
  function drive(name, value) {
    view.drivers = view.drivers.filter((d) => d !== name);
    view.drivers.push(name);
    view.touched.add(name);
    view.setValues[name] = String(value);
    while (view.drivers.length > view.dof) release(view.drivers[0]);
    showDrivers();
  }

  // Leaves joint `name` to be solved.
  function release(name) {
    view.drivers = view.drivers.filter((d) => d !== name);
    view.touched.delete(name);
    delete view.setValues[name];
    showDrivers();
  }

  // A loop joint's slider moves only while the joint drives; a solved one is read-only and
  // follows the report.
  function showDrivers() {
    for (const s of sliders()) {
      const name = s.dataset.joint;
      if (!view.loopJoints.has(name)) continue;
      const driving = view.drivers.includes(name);
      s.disabled = !driving;
      const box = document.querySelector('input[data-drive="' + name + '"]');
      box.checked = driving;
      box.closest('label').classList.toggle('solved', !driving);
    }
  }

  // A slider for every moving joint, within its limits (a full turn, or the model's size for
  // a slider, when it has none). On a closed chain each loop joint gets a "drive" box: the
  // first DOF of them drive at first.
  function buildSliders(model) {
    const box = $('#joints');
    const size = Math.max(...model.bodies.map((b) => b.outline_length), 1e-3);
    const closure = model.loop_closure;
    view.loopJoints = new Set(closure ? closure.solved : []);
    view.dof = closure ? closure.dof : 0;
    view.drivers = model.joints.map((j) => j.name).filter((n) => view.loopJoints.has(n))
      .slice(0, view.dof);
    if (closure) {
      const note = document.createElement('p');
      note.className = 'dof';
      note.dataset.role = 'dof';
      note.textContent = 'Closed chain, DOF ' + view.dof + ': tick ' +
        (view.dof === 1 ? 'the joint that drives' : 'the ' + view.dof + ' joints that drive') +
        ' it; the others are solved.';
      box.append(note);
    }
    for (const j of model.joints) {
      const [lo, hi] = j.limits || (j.kind === 'revolute' ? [-Math.PI, Math.PI] : [-size / 2,
        size / 2]);
      const step = Math.pow(10, Math.floor(Math.log10((hi - lo) / 200)));
      const label = document.createElement('label');
      const value = document.createElement('span');
      value.className = 'joint-value';
      const input = document.createElement('input');
      input.type = 'range';
      input.dataset.joint = j.name;
      input.min = String(lo);
      input.max = String(hi);
      input.step = String(step);
      input.value = String(j.value);
      input.dataset.value = String(j.value);
      // The value as given (a solved value unrounded by the slider's step).
      input.showValue = (v) => {
        value.textContent = j.kind === 'revolute'
          ? v.toFixed(3) + ' rad (' + (v * 180 / Math.PI).toFixed(1) + '°)' : v.toFixed(4);
      };
      input.showValue(j.value);
      input.addEventListener('input', () => {
        if (view.loopJoints.has(j.name) && !view.drivers.includes(j.name)) return;
        view.touched.add(j.name);
        view.setValues[j.name] = input.value;
        input.dataset.value = input.value;
        input.showValue(+input.value);
        schedule();
      });
      label.append(j.name + ' ');
      if (view.loopJoints.has(j.name)) {
        const drives = document.createElement('input');
        drives.type = 'checkbox';
        drives.dataset.drive = j.name;
        drives.title = 'this joint drives the loop (unticked: solved from the others)';
        drives.addEventListener('change', () => {
          if (drives.checked) drive(j.name, +input.dataset.value);
          else release(j.name);
          schedule();
        });
        const tag = document.createElement('span');
        tag.className = 'drive';
        tag.append(drives, ' drives');
        label.append(tag);
      }
      label.append(value, input);
      box.append(label);
    }
    if (!model.joints.length) box.append('(no moving joints)');
    showDrivers();
  }

  async function start() {
    try {
      const model = JSON.parse(await fetchText('/api/model'));
      view.model = model;
      $('[data-role=model]').textContent = model.name;
      document.title = 'chaingrasp view: ' + model.name;
      buildSliders(model);
    } catch (e) {
      showError(e.message);
      setState('error');
      return;
    }
    for (const id of ['mu', 'seed', 'floor']) $('#' + id).addEventListener('input', schedule);
    for (const id of ['objective', 'rule', 'covered']) {
      $('#' + id).addEventListener('change', schedule);
    }
    $('#floor-kind').addEventListener('change', () => {
      $('#floor').value = $('#floor-kind').value === 'absolute' ? '0.01' : '1';
      schedule();
    });
    $('#picture').addEventListener('click', onClick);
    $('#picture').addEventListener('mousemove', onMove);
    $('#picture').addEventListener('mouseleave', () => {
      $('[data-role=hover]').hidden = true;
    });
    const name = () => (view.model ? view.model.name : 'chaingrasp');
    $('#download-report').addEventListener('click', () =>
      download(name() + '.json', 'application/json', view.reportText));
    $('#download-svg').addEventListener('click', () =>
      download(name() + '.svg', 'image/svg+xml', view.svgText));
    await recompute();
  }

  start();
})();
