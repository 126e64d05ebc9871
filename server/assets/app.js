// rotor dashboard: plain JavaScript, no dependencies. Pages by path:
//   /                              studies (filter by state, newest first)
//   /studies/ID[?compare=ID2]      histories (Figs. 2-8), designs table, sweep views
//   /studies/ID/designs/K          one design's evaluation
// Data from the coordinator's /v1 read endpoints, polled with If-None-Match (304
// when unchanged). The token, when reads need one, is asked for once and kept in
// this tab's sessionStorage; it is only ever sent as an Authorization header.
'use strict';
(() => {
  const TOKEN_KEY = 'rotor.token';
  const POLL_MS = 1500;
  const SVG = 'http://www.w3.org/2000/svg';
  const COLORS = ['#0b5cad', '#c2410c', '#15803d', '#7c3aed', '#be123c', '#0e7490', '#a16207', '#4b5563'];
  const main = document.getElementById('main');
  const live = document.getElementById('live');
  // State the browser test (and a curious engineer) can read.
  const dash = (window.rotorDash = { polls: 0, renders: 0, page: '' });

  // ---- DOM helpers (text only through textContent: no HTML from data) ----
  function el(tag, attrs, ...kids) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (v === undefined || v === null || v === false) continue;
      if (k === 'class') e.className = v;
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
      else e.setAttribute(k, v === true ? '' : v);
    }
    for (const k of kids.flat()) if (k !== null && k !== undefined && k !== false) e.append(k instanceof Node ? k : String(k));
    return e;
  }
  function sv(tag, attrs, ...kids) {
    const e = document.createElementNS(SVG, tag);
    for (const [k, v] of Object.entries(attrs || {})) if (v !== undefined && v !== null) e.setAttribute(k, v);
    for (const k of kids.flat()) if (k !== null && k !== undefined) e.append(k instanceof Node ? k : String(k));
    return e;
  }
  function fmt(x, digits) {
    if (x === null || x === undefined || Number.isNaN(x)) return '—';
    if (typeof x !== 'number') return String(x);
    if (x === 0) return '0';
    const a = Math.abs(x);
    const s = a >= 1e5 || a < 1e-3 ? x.toExponential((digits || 4) - 1) : x.toPrecision(digits || 4);
    return s.replace('-', '−');
  }
  function fmtTime(ms) {
    if (!ms) return '—';
    const d = new Date(ms);
    const p = (n) => String(n).padStart(2, '0');
    return `${d.getFullYear()}-${p(d.getMonth() + 1)}-${p(d.getDate())} ${p(d.getHours())}:${p(d.getMinutes())}:${p(d.getSeconds())}`;
  }
  const complex = (re, im) => (Math.abs(im) < 1e-12 ? fmt(re) : `${fmt(re)} ${im < 0 ? '−' : '±'} ${fmt(Math.abs(im))}i`);
  const setCrumbs = (...items) => document.getElementById('crumbs').replaceChildren(...items.flatMap((x, i) => (i ? [' / ', x] : [x])));

  // ---- the coordinator's API: token, ETags, lost connections ----
  class NotFound extends Error {}
  const cache = new Map();
  let backoff = 1;
  let tokenWait = null;
  const banner = document.getElementById('banner');
  const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

  async function lost(why) {
    const wait = Math.min(backoff, 10);
    banner.textContent = `Connection to the coordinator lost (${why}); retrying in ${wait} s…`;
    banner.hidden = false;
    live.textContent = 'offline';
    await sleep(wait * 1000);
    backoff = Math.min(backoff * 2, 10);
  }
  function found() {
    if (!banner.hidden) banner.hidden = true;
    backoff = 1;
  }
  function askToken(message) {
    if (tokenWait) return tokenWait;
    const form = document.getElementById('login');
    const input = document.getElementById('token');
    document.getElementById('login-error').textContent = message || '';
    main.hidden = true;
    form.hidden = false;
    input.value = '';
    input.focus();
    tokenWait = new Promise((resolve) => {
      form.onsubmit = (ev) => {
        ev.preventDefault();
        sessionStorage.setItem(TOKEN_KEY, input.value.trim());
        input.value = '';
        form.hidden = true;
        main.hidden = false;
        tokenWait = null;
        resolve();
      };
    });
    return tokenWait;
  }

  /** GET `path` as JSON: `{data, changed}`; `changed` is false on a 304. */
  async function api(path) {
    for (;;) {
      const headers = { Accept: 'application/json' };
      const token = sessionStorage.getItem(TOKEN_KEY);
      if (token) headers.Authorization = 'Bearer ' + token;
      const old = cache.get(path);
      if (old) headers['If-None-Match'] = old.etag;
      let r;
      try {
        r = await fetch(path, { headers, cache: 'no-store' });
      } catch (e) {
        await lost('no answer');
        continue;
      }
      if (r.status >= 500) {
        await lost(`HTTP ${r.status}`);
        continue;
      }
      found();
      if (r.status === 304 && old) return { data: old.data, changed: false };
      if (r.status === 401) {
        await askToken(token ? 'The coordinator refused that token.' : '');
        continue;
      }
      if (r.status === 403) {
        await askToken('That token may not read studies: give one with the reader role.');
        continue;
      }
      if (r.status === 404) throw new NotFound(path);
      if (!r.ok) throw new Error(`${path}: HTTP ${r.status}`);
      const data = await r.json();
      const etag = r.headers.get('ETag');
      if (etag) cache.set(path, { etag, data });
      return { data, changed: true };
    }
  }

  /** Runs `step` now and again every POLL_MS while it returns true. */
  async function poll(step) {
    for (;;) {
      dash.polls++;
      let again;
      try {
        again = await step();
      } catch (e) {
        if (e instanceof NotFound) return notFound();
        main.replaceChildren(el('p', { class: 'bad' }, String(e.message || e)));
        return;
      }
      live.textContent = again ? `live · updated ${fmtTime(Date.now()).slice(11)}` : '';
      if (!again) return;
      await sleep(POLL_MS);
    }
  }

  function notFound() {
    dash.page = 'notfound';
    document.title = 'Not found · rotor dashboard';
    setCrumbs();
    main.replaceChildren(
      el('div', { class: 'notfound' },
        el('h1', {}, '404 — not found'),
        el('p', {}, 'No study or design at ', el('code', {}, location.pathname), '.'),
        el('p', {}, el('a', { href: '/' }, 'All studies'))));
    main.focus();
  }

  // ---- charts (SVG) ----
  function niceTicks(lo, hi, n) {
    if (!(hi > lo)) {
      const d = Math.abs(lo) * 0.1 || 1;
      lo -= d;
      hi += d;
    }
    const raw = (hi - lo) / n;
    const mag = 10 ** Math.floor(Math.log10(raw));
    const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw);
    const t0 = Math.floor(lo / step) * step;
    const ticks = [];
    for (let k = 0; k < 50; k++) {
      const t = t0 + k * step;
      ticks.push(Math.abs(t) < step * 1e-9 ? 0 : t);
      if (t >= hi - step * 1e-9) break;
    }
    return { lo: ticks[0], hi: ticks[ticks.length - 1], ticks };
  }
  function extent(values) {
    const v = values.filter((x) => Number.isFinite(x));
    return v.length ? [Math.min(...v), Math.max(...v)] : [0, 1];
  }

  /**
   * A chart: `series` [{name, color, points: [{x, y, filled, label}], line, dash}],
   * `refs` horizontal lines [{y, label}], axis labels with quantity and unit.
   */
  function chart(o) {
    const W = 520, H = 270, L = 70, R = 12, T = 12, B = 42;
    const pts = o.series.flatMap((s) => s.points);
    const xs = niceTicks(...extent(pts.map((p) => p.x).concat(o.xInclude || [])), o.xTicks || 6);
    const ys = niceTicks(...extent(pts.map((p) => p.y).concat((o.refs || []).map((r) => r.y)).concat(o.yInclude || [])), 5);
    const X = (x) => L + ((x - xs.lo) / (xs.hi - xs.lo || 1)) * (W - L - R);
    const Y = (y) => H - B - ((y - ys.lo) / (ys.hi - ys.lo || 1)) * (H - T - B);
    const g = sv('svg', { class: 'chart', viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': `${o.title}: ${o.yLabel} against ${o.xLabel}` });
    const axis = sv('g', { class: 'axis' });
    for (const t of ys.ticks) {
      axis.append(sv('line', { class: 'gridline', x1: L, x2: W - R, y1: Y(t), y2: Y(t) }));
      axis.append(sv('text', { x: L - 5, y: Y(t) + 4, 'text-anchor': 'end' }, fmt(t, 3)));
    }
    for (const t of xs.ticks) {
      if (o.xInteger && !Number.isInteger(t)) continue;
      axis.append(sv('line', { x1: X(t), x2: X(t), y1: H - B, y2: H - B + 4 }));
      axis.append(sv('text', { x: X(t), y: H - B + 16, 'text-anchor': 'middle' }, o.xInteger ? String(t) : fmt(t, 3)));
    }
    axis.append(sv('path', { d: `M${L},${T}V${H - B}H${W - R}`, fill: 'none' }));
    if (o.xZero && xs.lo < 0 && xs.hi > 0) axis.append(sv('line', { class: 'ref', x1: X(0), x2: X(0), y1: T, y2: H - B }));
    axis.append(sv('text', { x: (L + W - R) / 2, y: H - 6, 'text-anchor': 'middle' }, o.xLabel));
    axis.append(sv('text', { transform: `translate(12 ${(T + H - B) / 2}) rotate(-90)`, 'text-anchor': 'middle' }, o.yLabel));
    g.append(axis);
    for (const r of o.refs || []) {
      g.append(sv('line', { class: 'ref', x1: L, x2: W - R, y1: Y(r.y), y2: Y(r.y) }));
      g.append(sv('text', { x: W - R - 2, y: Y(r.y) - 3, 'text-anchor': 'end', fill: '#b3261e' }, r.label));
    }
    o.series.forEach((s) => {
      const ps = s.points.filter((p) => Number.isFinite(p.x) && Number.isFinite(p.y));
      if (s.line !== false && ps.length > 1) {
        g.append(sv('path', { d: ps.map((p, i) => `${i ? 'L' : 'M'}${X(p.x).toFixed(1)},${Y(p.y).toFixed(1)}`).join(''), fill: 'none', stroke: s.color, 'stroke-width': 1.6, 'stroke-dasharray': s.dash }));
      }
      for (const p of ps) {
        const shape = p.shape === 'square'
          ? sv('rect', { x: X(p.x) - 3.5, y: Y(p.y) - 3.5, width: 7, height: 7 })
          : sv('circle', { cx: X(p.x), cy: Y(p.y), r: p.big ? 5 : 3.5 });
        shape.setAttribute('fill', p.filled ? s.color : '#fff');
        shape.setAttribute('stroke', s.color);
        shape.setAttribute('stroke-width', p.big ? 2.5 : 1.4);
        shape.setAttribute('class', 'pt');
        if (p.label) shape.append(sv('title', {}, p.label));
        g.append(shape);
      }
    });
    const legend = o.series.length > 1 || o.note
      ? el('div', { class: 'legend' }, o.series.map((s) => el('span', { style: `--c:${s.color}` }, s.name)), o.note ? el('em', { class: 'muted' }, o.note) : null)
      : null;
    return el('figure', { id: o.id, 'data-points': pts.length }, el('figcaption', {}, o.title), g, legend);
  }

  /** Parallel coordinates: one axis per `axes` [{name, get}], one line per row. */
  function parallel(o) {
    // Axes on which every row has the same value say nothing: left out.
    o.axes = o.axes.filter((a) => {
      const [lo, hi] = extent(o.rows.map(a.get));
      return hi > lo;
    });
    const W = Math.max(520, o.axes.length * 90), H = 310, T = 40, B = 30, L = 40, R = 40;
    const g = sv('svg', { class: 'chart', viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': o.title });
    const step = (W - L - R) / Math.max(1, o.axes.length - 1);
    const scales = o.axes.map((a) => {
      const t = niceTicks(...extent(o.rows.map(a.get)), 4);
      return (v) => H - B - ((v - t.lo) / (t.hi - t.lo || 1)) * (H - T - B);
    });
    o.axes.forEach((a, i) => {
      const t = niceTicks(...extent(o.rows.map(a.get)), 4);
      const x = L + i * step;
      g.append(sv('line', { x1: x, x2: x, y1: T, y2: H - B, stroke: '#888' }));
      // The last part of a dotted path, staggered so that neighbours do not overlap.
      g.append(sv('text', { x, y: i % 2 ? T - 8 : T - 22, 'text-anchor': 'middle' }, a.name.split('.').pop(), sv('title', {}, a.name)));
      for (const v of t.ticks) g.append(sv('text', { x: x + 3, y: scales[i](v) + 4, 'font-size': 9, fill: '#5b6470' }, fmt(v, 3)));
    });
    for (const r of o.rows) {
      const d = o.axes.map((a, i) => {
        const v = a.get(r);
        return Number.isFinite(v) ? `${i ? 'L' : 'M'}${(L + i * step).toFixed(1)},${scales[i](v).toFixed(1)}` : '';
      }).join('');
      const p = sv('path', { d, fill: 'none', stroke: o.color(r), 'stroke-width': 1.3, 'stroke-opacity': 0.75 });
      p.append(sv('title', {}, o.label(r)));
      g.append(p);
    }
    return el('figure', { id: o.id, 'data-points': o.rows.length }, el('figcaption', {}, o.title), g, el('div', { class: 'legend' }, el('span', { style: '--c:#15803d' }, 'feasible'), el('span', { style: '--c:#b3261e' }, 'infeasible')));
  }

  // ---- sortable tables ----
  function table(o) {
    // o: {id, caption, columns: [{key, label, get, fmt, cls}], rows, sort: {key, dir}}
    const sort = o.sort;
    const col = o.columns.find((c) => c.key === sort.key) || o.columns[0];
    const val = (r) => col.get(r);
    const rows = o.rows.slice().sort((a, b) => {
      const x = val(a), y = val(b);
      const c = x === y ? 0 : x === null || x === undefined ? 1 : y === null || y === undefined ? -1 : x < y ? -1 : 1;
      return sort.dir === 'asc' ? c : -c;
    });
    const head = el('tr', {}, o.columns.map((c) =>
      el('th', { scope: 'col', class: c.cls, 'aria-sort': c.key === sort.key ? (sort.dir === 'asc' ? 'ascending' : 'descending') : null },
        el('button', { type: 'button', 'data-key': c.key, onclick: () => {
          sort.dir = sort.key === c.key && sort.dir === 'asc' ? 'desc' : 'asc';
          sort.key = c.key;
          o.onsort();
          const b = document.querySelector(`#${o.id} th button[data-key="${c.key}"]`);
          if (b) b.focus();
        } }, c.label))));
    const body = rows.map((r) => el('tr', {}, o.columns.map((c) => {
      const v = c.get(r);
      const shown = c.fmt ? c.fmt(v, r) : fmt(v);
      return el('td', { class: (typeof c.cls === 'function' ? c.cls(v, r) : c.cls) || null }, shown);
    })));
    return el('div', { class: 'table-wrap' }, el('table', { id: o.id }, el('caption', { class: 'muted', style: 'text-align:left;padding:.3rem' }, o.caption), el('thead', {}, head), el('tbody', {}, body)));
  }
  function replaceKeepingFocus(container, node) {
    const a = document.activeElement;
    const key = a && a.dataset ? a.dataset.key : null;
    container.replaceChildren(node);
    if (key) {
      const b = container.querySelector(`button[data-key="${key}"]`);
      if (b) b.focus();
    }
  }

  // ---- page: the studies ----
  function studiesPage() {
    dash.page = 'studies';
    document.title = 'Studies · rotor dashboard';
    setCrumbs();
    const params = new URLSearchParams(location.search);
    let filter = params.get('state') || '';
    const sort = { key: 'created', dir: 'desc' };
    const holder = el('div', { id: 'studies' });
    const select = el('select', { id: 'state-filter', onchange: () => {
      filter = select.value;
      const q = filter ? `?state=${encodeURIComponent(filter)}` : '';
      history.replaceState(null, '', location.pathname + q);
      render();
    } }, ['', 'running', 'finished', 'failed', 'cancelled'].map((s) => el('option', { value: s, selected: s === filter }, s || 'all')));
    main.replaceChildren(el('h1', {}, 'Studies'), el('div', { class: 'controls' }, el('label', { for: 'state-filter' }, 'State '), select), holder);
    let studies = [];
    function render() {
      dash.renders++;
      const rows = studies.filter((s) => !filter || s.state === filter);
      if (!studies.length) {
        holder.replaceChildren(el('p', {}, 'No studies yet. Submit one with ', el('code', {}, 'rotor submit STUDY.toml --server ' + location.origin), '.'));
        return;
      }
      replaceKeepingFocus(holder, table({
        id: 'studies-table', caption: `${rows.length} of ${studies.length} studies`, rows, sort, onsort: render,
        columns: [
          { key: 'name', label: 'Name', get: (s) => s.name, fmt: (v, s) => el('a', { href: `/studies/${encodeURIComponent(s.id)}` }, v), cls: 'l' },
          { key: 'kind', label: 'Kind', get: (s) => s.kind || 'optimization', fmt: (v) => v, cls: 'l' },
          { key: 'state', label: 'State', get: (s) => s.state, fmt: (v) => v, cls: (v) => 'l state-' + v },
          { key: 'phase', label: 'Phase', get: (s) => s.phase, fmt: (v) => v.replace('_', ' '), cls: 'l' },
          { key: 'designs', label: 'Designs evaluated / total', get: (s) => s.designs_evaluated, fmt: (v, s) => `${v} / ${s.designs_total}` },
          { key: 'best', label: 'Best feasible objective', get: (s) => (s.best_feasible ? s.best_feasible.objective : null), fmt: (v, s) => (v === null ? '—' : `${fmt(v)} (design ${s.best_feasible.index})`) },
          { key: 'created', label: 'Created', get: (s) => s.created_ms, fmt: fmtTime },
        ],
      }));
    }
    poll(async () => {
      const r = await api('/v1/studies');
      if (r.changed) {
        studies = r.data;
        render();
      }
      return true;
    });
  }

  // ---- page: a study ----
  const phaseName = (p) => p.replace('_', ' ');
  function seriesOf(hist, name, color, get, opts) {
    return Object.assign({
      name, color,
      points: hist.points.filter((p) => p.design.objective !== null || get(p) !== undefined).map((p) => ({
        x: p.design.index, y: get(p), filled: p.design.feasible === false,
        label: `design ${p.design.index} (${phaseName(p.design.phase)}): ${fmt(get(p))}${p.design.feasible === false ? ', infeasible' : ''}`,
      })).filter((q) => Number.isFinite(q.y)),
    }, opts || {});
  }
  const named = (list, name) => {
    const x = (list || []).find((v) => v.name === name);
    return x ? x.value : undefined;
  };

  function historyFigures(hist, other) {
    const figs = [];
    const xLabel = 'design index k (–)';
    const objSeries = [seriesOf(hist, hist.study.name, COLORS[0], (p) => p.design.objective)];
    if (other) objSeries.push(seriesOf(other, `${other.study.name} (compare)`, COLORS[1], (p) => p.design.objective, { dash: '5 3' }));
    // Several flight conditions: the objective at each, side by side.
    const conditions = [...new Set(hist.points.flatMap((p) => Object.keys(p.design.condition_objectives || {})))];
    conditions.forEach((c, i) => objSeries.push(seriesOf(hist, `at ${c}`, COLORS[(i + 2) % COLORS.length], (p) => (p.design.condition_objectives || {})[c], { dash: '2 2' })));
    figs.push(chart({ id: 'fig-objective', title: 'Objective (Fig. 2; filled: infeasible)', xLabel, yLabel: hist.objective_label, series: objSeries, xInteger: true, note: 'filled markers: infeasible designs' }));
    hist.variables.forEach((v, i) => {
      const series = [seriesOf(hist, hist.study.name, COLORS[(i + 2) % COLORS.length], (p) => p.design.variables[v.name])];
      if (other && other.variables.some((w) => w.name === v.name)) series.push(seriesOf(other, `${other.study.name} (compare)`, COLORS[1], (p) => p.design.variables[v.name], { dash: '5 3' }));
      figs.push(chart({ id: `fig-var-${i}`, title: `Design variable ${v.name}`, xLabel, yLabel: v.quantity, series, xInteger: true, refs: [{ y: v.lower, label: 'lower bound' }, { y: v.upper, label: 'upper bound' }] }));
    });
    if (hist.points.some((p) => p.t_f_s !== null && p.t_f_s !== undefined)) {
      figs.push(chart({ id: 'fig-tf', title: 'Time to the inflexion point T_F (Fig. 5)', xLabel, yLabel: 'T_F (s)', series: [seriesOf(hist, 'T_F', COLORS[3], (p) => p.t_f_s)], xInteger: true, refs: [{ y: hist.t_f_limit_s, label: `limit ${hist.t_f_limit_s} s` }] }));
    }
    const modes = [...new Set(hist.points.flatMap((p) => p.exponents.map((e) => e.name)))];
    if (modes.length) {
      const worst = (m) => Math.max(...hist.points.map((p) => named(p.exponents, m)).filter(Number.isFinite));
      const least = modes.sort((a, b) => worst(b) - worst(a)).slice(0, 3);
      figs.push(chart({ id: 'fig-damping', title: 'Damping of the least stable blade modes (Fig. 6)', xLabel, yLabel: 'Floquet exponent real part ζ (1/rev)', series: least.map((m, i) => seriesOf(hist, m, COLORS[(i + 4) % COLORS.length], (p) => named(p.exponents, m))), xInteger: true, refs: [{ y: 0, label: 'neutral' }] }));
    }
    if (hist.points.some((p) => p.root_load_ratios.length)) {
      figs.push(chart({ id: 'fig-loads', title: 'Root-load ratios to the baseline (Fig. 7)', xLabel, yLabel: 'design / baseline peak-to-peak (–)', series: [...new Set(hist.points.flatMap((p) => p.root_load_ratios.map((r) => r.name)))].map((n, i) => seriesOf(hist, n, COLORS[(i + 5) % COLORS.length], (p) => named(p.root_load_ratios, n))), xInteger: true, refs: [{ y: 1, label: 'baseline' }] }));
    }
    figs.push(chart({ id: 'fig-constraints', title: 'Constraints g (≤ 0 satisfied)', xLabel, yLabel: 'g (normalized, –)', series: hist.constraints.map((n, i) => seriesOf(hist, n, COLORS[i % COLORS.length], (p) => (p.design.constraints ? p.design.constraints[n] : undefined))), xInteger: true, refs: [{ y: 0, label: 'g = 0' }] }));
    if (hist.points.some((p) => p.poles.length)) {
      const last = hist.points.filter((p) => p.poles.length).slice(-1)[0];
      const poles = (mode, shape, color) => ({
        name: mode === 'phugoid' ? 'phugoid' : 'short period', color, line: false,
        // `phugoid`, or with several flight conditions `phugoid@mu30`.
        points: hist.points.flatMap((p) => p.poles.filter((q) => q.mode === mode || q.mode.startsWith(`${mode}@`)).map((q) => ({
          x: q.re, y: q.im, shape, filled: p === last, big: p === last,
          label: `design ${p.design.index} ${q.mode.replace('_', ' ')}: ${complex(q.re, q.im)} 1/s`,
        }))),
      });
      figs.push(chart({ id: 'fig-poles', title: 'Flight poles in the s-plane (Fig. 8)', xLabel: 'real part (1/s)', yLabel: 'imaginary part (rad/s)', series: [poles('phugoid', 'circle', COLORS[0]), poles('short_period', 'square', COLORS[1])], xZero: true, refs: [{ y: 0, label: '' }], note: `filled: latest design (${last.design.index})` }));
    }
    return figs;
  }

  function sweepFigures(hist, state) {
    const axesNames = hist.parameters.concat(hist.variables.map((v) => v.name));
    const axisLabel = (n) => {
      const v = hist.variables.find((w) => w.name === n);
      return v ? `${n}: ${v.quantity}` : `${n} (study-file value, its unit in docs/study-file.md)`;
    };
    const get = (p, n) => (n in p.design.parameters ? p.design.parameters[n] : p.design.variables[n]);
    const outputs = ['objective'].concat(hist.constraints);
    const out = (p, n) => (n === 'objective' ? p.design.objective : p.design.constraints ? p.design.constraints[n] : undefined);
    const evaluated = hist.points.filter((p) => p.design.objective !== null && p.design.objective !== undefined);
    if (!state.x) state.x = axesNames[0];
    if (!state.y) state.y = 'objective';
    const xs = el('select', { id: 'sweep-x', onchange: () => { state.x = xs.value; state.redraw(); } }, axesNames.map((n) => el('option', { value: n, selected: n === state.x }, n)));
    const ys = el('select', { id: 'sweep-y', onchange: () => { state.y = ys.value; state.redraw(); } }, outputs.map((n) => el('option', { value: n, selected: n === state.y }, n)));
    const scatter = chart({
      id: 'fig-sweep-scatter', title: `Sweep: ${state.y} against ${state.x}`, xLabel: axisLabel(state.x),
      yLabel: state.y === 'objective' ? hist.objective_label : `${state.y} (g, –)`, xInteger: false,
      series: [{ name: state.y, color: COLORS[0], line: false, points: evaluated.map((p) => ({ x: get(p, state.x), y: out(p, state.y), filled: p.design.feasible === false, label: `design ${p.design.index}: ${state.x} = ${fmt(get(p, state.x))}, ${state.y} = ${fmt(out(p, state.y))}` })) }],
      refs: state.y === 'objective' ? [] : [{ y: 0, label: 'g = 0' }], note: 'filled markers: infeasible designs',
    });
    const pc = parallel({
      id: 'fig-sweep-parallel', title: 'Parallel coordinates: parameters, objective, constraints',
      axes: axesNames.map((n) => ({ name: n, get: (p) => get(p, n) })).concat(outputs.map((n) => ({ name: n, get: (p) => out(p, n) }))),
      rows: evaluated, color: (p) => (p.design.feasible ? '#15803d' : '#b3261e'), label: (p) => `design ${p.design.index}`,
    });
    return [el('div', { class: 'controls' }, el('label', { for: 'sweep-x' }, 'x '), xs, el('label', { for: 'sweep-y' }, 'y '), ys), el('div', { class: 'grid' }, scatter), pc];
  }

  function studyPage(id) {
    dash.page = 'study';
    const params = new URLSearchParams(location.search);
    let compareId = params.get('compare') || '';
    const sort = { key: 'index', dir: 'asc' };
    const sweepState = {};
    const title = el('h1', {}, 'Study');
    const summary = el('dl', { class: 'kv', id: 'summary' });
    const compare = el('select', { id: 'compare', onchange: () => {
      compareId = compare.value;
      history.replaceState(null, '', location.pathname + (compareId ? `?compare=${encodeURIComponent(compareId)}` : ''));
      other = null;
      refresh(true);
    } });
    const figures = el('div', { class: 'grid', id: 'figures' });
    const sweepHolder = el('div', { id: 'sweep' });
    const tableHolder = el('div', { id: 'designs' });
    main.replaceChildren(title, summary,
      el('div', { class: 'controls' }, el('label', { for: 'compare' }, 'Compare with '), compare, el('a', { href: `/v1/studies/${encodeURIComponent(id)}/export?format=csv`, id: 'csv-link', onclick: downloadCsv }, 'designs as CSV')),
      sweepHolder, el('h2', {}, 'Iteration histories'), figures, el('h2', {}, 'Designs'), tableHolder);
    let hist = null, other = null, studies = [];

    async function downloadCsv(ev) {
      // Through fetch, so that the token goes in a header, never the URL.
      ev.preventDefault();
      const headers = {};
      const t = sessionStorage.getItem(TOKEN_KEY);
      if (t) headers.Authorization = 'Bearer ' + t;
      const r = await fetch(ev.currentTarget.getAttribute('href'), { headers });
      const a = el('a', { href: URL.createObjectURL(await r.blob()), download: `${id}.csv` });
      a.click();
      URL.revokeObjectURL(a.href);
    }

    function renderTable() {
      const cols = [
        { key: 'index', label: 'k', get: (p) => p.design.index, fmt: (v) => el('a', { href: `/studies/${encodeURIComponent(id)}/designs/${v}` }, String(v)), cls: 'l' },
        { key: 'phase', label: 'Phase', get: (p) => p.design.phase, fmt: phaseName, cls: 'l' },
        { key: 'state', label: 'State', get: (p) => p.design.state, fmt: (v) => v, cls: 'l' },
        { key: 'feasible', label: 'Feasible', get: (p) => (p.design.feasible === null || p.design.feasible === undefined ? null : p.design.feasible ? 1 : 0), fmt: (v) => (v === null ? '—' : v ? 'yes' : 'no'), cls: (v) => (v === 0 ? 'bad' : v === 1 ? 'ok' : null) },
        { key: 'objective', label: 'Objective', get: (p) => p.design.objective },
      ];
      for (const n of hist.parameters) cols.push({ key: 'p:' + n, label: n, get: (p) => p.design.parameters[n] });
      for (const v of hist.variables) cols.push({ key: 'v:' + v.name, label: v.name, get: (p) => p.design.variables[v.name] });
      cols.push({ key: 'gmax', label: 'Largest g', get: (p) => (p.max_constraint ? p.max_constraint.value : null), cls: (v) => (v > 0 ? 'bad' : null) });
      cols.push({ key: 'gname', label: 'of', get: (p) => (p.max_constraint ? p.max_constraint.name : null), fmt: (v) => v || '—', cls: 'l' });
      if (hist.points.some((p) => p.t_f_s !== null && p.t_f_s !== undefined)) cols.push({ key: 'tf', label: 'T_F (s)', get: (p) => p.t_f_s });
      const n = hist.points.filter((p) => p.design.state !== 'pending').length;
      replaceKeepingFocus(tableHolder, table({ id: 'designs-table', caption: `${hist.points.length} designs, ${n} settled`, rows: hist.points, sort, onsort: renderTable, columns: cols }));
    }
    function render() {
      dash.renders++;
      const s = hist.study;
      document.title = `${s.name} · rotor dashboard`;
      setCrumbs(el('a', { href: '/' }, 'studies'), s.name);
      title.textContent = `${s.name} (${hist.kind})`;
      const kv = [
        ['State', s.state + (s.finish_reason ? ` (${s.finish_reason})` : '') + (s.error ? ` — ${s.error}` : '')],
        ['Phase', phaseName(s.phase)],
        ['Optimizer calls', s.iterations],
        ['Designs', `${s.designs_evaluated} evaluated, ${s.designs_failed} failed, ${s.designs_in_flight} in flight, ${s.designs_total} in all`],
        ['Best feasible', s.best_feasible ? el('span', {}, `${fmt(s.best_feasible.objective)} (`, el('a', { href: `/studies/${encodeURIComponent(id)}/designs/${s.best_feasible.index}` }, `design ${s.best_feasible.index}`), ')') : 'none yet'],
        ['Created', fmtTime(s.created_ms)],
        ['Study id', s.id],
      ];
      summary.replaceChildren(...kv.flatMap(([k, v]) => [el('dt', {}, k), el('dd', {}, v)]));
      compare.replaceChildren(el('option', { value: '' }, 'no other study'), ...studies.filter((x) => x.id !== id).map((x) => el('option', { value: x.id, selected: x.id === compareId }, `${x.name} (${fmtTime(x.created_ms)})`)));
      figures.replaceChildren(...historyFigures(hist, other));
      if (hist.kind === 'sweep') {
        sweepState.redraw = () => sweepHolder.replaceChildren(el('h2', {}, 'Sweep'), ...sweepFigures(hist, sweepState));
        sweepState.redraw();
      }
      renderTable();
    }
    async function refresh(force) {
      const r = await api(`/v1/studies/${encodeURIComponent(id)}/history`);
      let changed = r.changed || force;
      hist = r.data;
      const l = await api('/v1/studies');
      if (l.changed) {
        studies = l.data.slice().sort((a, b) => b.created_ms - a.created_ms);
        changed = true;
      }
      if (compareId) {
        try {
          const o = await api(`/v1/studies/${encodeURIComponent(compareId)}/history`);
          if (o.changed || !other) changed = true;
          other = o.data;
        } catch (e) {
          if (!(e instanceof NotFound)) throw e;
          other = null;
        }
      }
      if (changed) render();
      return hist.study.state === 'running' || (other && other.study.state === 'running');
    }
    poll(() => refresh(false));
  }

  // ---- page: a design ----
  const DERIV_SI = {
    x_u: '1/s', x_w: '1/s', x_q: 'm/(s rad)', x_theta_0: 'm/(s² rad)', x_theta_1s: 'm/(s² rad)',
    z_u: '1/s', z_w: '1/s', z_q: 'm/(s rad)', z_theta_0: 'm/(s² rad)', z_theta_1s: 'm/(s² rad)',
    m_u: 'rad/(m s)', m_w: 'rad/(m s)', m_q: '1/s', m_wdot: 'rad/m', m_theta_0: '1/s²', m_theta_1s: '1/s²',
  };
  const derivName = (k) => k.replace('theta_', 'θ').replace('wdot', 'ẇ').replace(/^(.)_/, (m, a) => a.toUpperCase() + '_');
  function card(titleText, ...body) {
    return el('section', { class: 'card', 'aria-label': titleText }, el('h2', {}, titleText), ...body);
  }
  function kvList(pairs) {
    return el('dl', { class: 'kv' }, pairs.flatMap(([k, v]) => [el('dt', {}, k), el('dd', {}, v)]));
  }
  function simpleTable(id, head, rows) {
    return el('div', { class: 'table-wrap' }, el('table', { id }, el('thead', {}, el('tr', {}, head.map((h, i) => el('th', { scope: 'col', class: i ? null : 'l' }, h)))), el('tbody', {}, rows.map((r) => el('tr', {}, r.map((c, i) => el('td', { class: i ? null : 'l' }, c)))))));
  }
  function designPage(id, index) {
    dash.page = 'design';
    const path = `/v1/studies/${encodeURIComponent(id)}/designs/${index}`;
    poll(async () => {
      const r = await api(path);
      if (r.changed) renderDesign(id, index, r.data);
      return r.data.state === 'pending';
    });
  }
  function renderDesign(id, index, d) {
    dash.renders++;
    document.title = `Design ${index} · rotor dashboard`;
    setCrumbs(el('a', { href: '/' }, 'studies'), el('a', { href: `/studies/${encodeURIComponent(id)}` }, 'study'), `design ${index}`);
    const ev = d.evaluation || {};
    const dg = ev.diagnostics || {};
    const cards = [];
    const vars = Object.entries(d.variables).map(([k, v]) => [k, fmt(v, 6)]);
    const pars = Object.entries(d.parameters || {}).map(([k, v]) => [k, fmt(v, 6)]);
    cards.push(card('Design',
      kvList([['Phase', phaseName(d.phase)], ['State', d.state], ['Optimizer call', d.iteration],
        ['Feasible', d.feasible === null || d.feasible === undefined ? '—' : d.feasible ? 'yes' : 'no'],
        ['Objective', fmt(d.objective, 6)], ...(d.failure ? [['Failure', d.failure]] : []), ...vars, ...pars])));
    if (d.constraints) {
      const rows = Object.entries(d.constraints).sort((a, b) => b[1] - a[1]).map(([n, g]) => [n, fmt(g), fmt(-g), el('span', { class: g > 0 ? 'bad' : 'ok' }, g > 0 ? 'violated' : 'satisfied')]);
      cards.push(card('Constraints (g ≤ 0)', simpleTable('constraints-table', ['constraint', 'g (–)', 'margin −g (–)', 'status'], rows)));
    }
    if (Array.isArray(dg.conditions)) {
      // Several flight conditions: one row each, side by side.
      const rows = dg.conditions.map((c) => {
        const f = (c.diagnostics || {}).flight || {};
        const ph = (f.modes || {}).phugoid;
        const lag = ((c.diagnostics || {}).stability || {}).exponents || [];
        const lags = lag.filter((e) => e.kind === 'lag').sort((a, b) => b.real_per_rev - a.real_per_rev);
        return [c.name, fmt(c.advance_ratio), fmt(c.objective), ph ? complex(ph.roots[0].re, ph.roots[0].im) : '—',
          lags.length ? `${lags[0].kind} ${lags[0].ordinal}: ${fmt(lags[0].real_per_rev)}` : '—',
          fmt(f.t_f_s), el('span', { class: c.feasible ? 'ok' : 'bad' }, c.feasible ? 'feasible' : 'infeasible')];
      });
      cards.push(card(`Flight conditions (objective: ${dg.objective_kind || '—'})`, simpleTable('conditions-table',
        ['condition', 'μ (–)', 'ζ_P (1/s)', 'phugoid root (1/s)', 'least damped lag ζ (1/rev)', 'T_F (s)', 'status'], rows)));
    }
    if (dg.flight) {
      const f = dg.flight;
      const m = f.modes;
      const near = (e) => {
        let best = 'real mode', dist = Infinity;
        for (const [name, mode] of [['phugoid', m.phugoid], ['short period', m.short_period]]) {
          for (const r of mode.roots) {
            const dd = Math.hypot(r.re - e.re, r.im - e.im);
            if (dd < dist) { dist = dd; best = name; }
          }
        }
        return best;
      };
      const pair = (mode) => (mode.oscillatory ? complex(mode.roots[0].re, mode.roots[0].im) : mode.roots.map((r) => fmt(r.re)).join(', '));
      cards.push(card('Flight modes',
        el('p', { id: 'phugoid-root' }, el('strong', {}, 'Phugoid root: '), `${pair(m.phugoid)} 1/s`, ` (ζ ${fmt(m.phugoid.damping_ratio)}, ω_n ${fmt(m.phugoid.natural_frequency_rad_s)} rad/s)`),
        el('p', {}, el('strong', {}, 'Short period: '), `${pair(m.short_period)} 1/s`, m.short_period.oscillatory ? '' : ' (two real roots)'),
        simpleTable('eigen-table', ['mode', 'eigenvalue (1/s)', 'real (1/s)', 'imaginary (rad/s)'], f.eigenvalues.map((e) => [near(e), complex(e.re, e.im), fmt(e.re), fmt(e.im)])),
        kvList([['ζ_P, objective', `${fmt(f.phugoid_real_part_per_s)} 1/s`], ['T_F', `${fmt(f.t_f_s)} s (limit ${fmt(f.settings.t_f_limit_s)} s)`], ['n̈ at the limit', `${fmt(f.n_ddot_at_limit_per_s2)} g/s²`]])));
      cards.push(card('Stability and control derivatives',
        simpleTable('deriv-table', ['derivative', 'SI', 'SI unit', "paper's units (–)"], Object.keys(DERIV_SI).map((k) => [derivName(k), fmt(f.derivatives[k]), DERIV_SI[k], fmt(f.derivatives_paper[k])]))));
    }
    if (dg.trim) {
      const t = dg.trim;
      cards.push(card('Trim', kvList([
        ['θ₀', `${fmt(t.theta_0_deg)}°`], ['θ_1c', `${fmt(t.theta_1c_deg)}°`], ['θ_1s', `${fmt(t.theta_1s_deg)}°`], ['fuselage pitch θ_F', `${fmt(t.pitch_attitude_deg)}°`],
        ['λ_i (by ΩR)', fmt(t.induced_inflow)], ['λ (by ΩR)', fmt(t.total_inflow)], ['C_T', fmt(t.thrust_coefficient)], ['side force (ρA(ΩR)²)', fmt(t.side_force)],
        ['Newton iterations', t.iterations], ['residual (max norm)', fmt(t.residual_norm)], ...(dg.advance_ratio !== undefined ? [['μ', fmt(dg.advance_ratio)]] : [])])));
    }
    if (dg.stability) {
      cards.push(card('Floquet exponents', simpleTable('floquet-table', ['mode', 'ζ (1/rev)', 'ω (1/rev)', 'ζΩ (1/s)', 'damping ratio (–)', 'participation (–)'],
        dg.stability.exponents.map((e) => [`${e.kind} ${e.ordinal}`, fmt(e.real_per_rev), fmt(e.imag_per_rev), fmt(e.real_per_s), fmt(e.damping_ratio), fmt(e.participation, 3)]))));
    }
    if (dg.modes) {
      cards.push(card('Blade frequencies (rotating)', simpleTable('modes-table', ['mode', 'ω/Ω (1/rev)'], dg.modes.map((m) => [`${m.kind} ${m.ordinal}`, fmt(m.frequency_per_rev, 5)]))));
    }
    if (dg.root_loads) {
      const rl = dg.root_loads;
      const b = rl.baseline.peak_to_peak;
      cards.push(card('Root loads, peak to peak (m₀Ω²R³)', simpleTable('loads-table', ['load', 'design', 'baseline', 'ratio (–)', 'allowed ratio (–)'], [
        ['flap bending M_yR', fmt(rl.design.flap_bending), fmt(b.flap_bending), fmt(rl.flap_bending_ratio), fmt(1 + rl.delta_m_y)],
        ['torsion M_xR', fmt(rl.design.torsion), fmt(b.torsion), fmt(rl.torsion_ratio), fmt(1 + rl.delta_m_x)],
        ['lag bending', fmt(rl.design.lag_bending), fmt(b.lag_bending), '—', '—'],
      ])));
    }
    if (!d.evaluation && d.state === 'pending') cards.push(card('Evaluation', el('p', {}, 'Not evaluated yet; this page updates when it is.')));
    const prev = index > 0 ? el('a', { href: `/studies/${encodeURIComponent(id)}/designs/${index - 1}`, rel: 'prev' }, `← design ${index - 1}`) : null;
    const next = el('a', { href: `/studies/${encodeURIComponent(id)}/designs/${index + 1}`, rel: 'next' }, `design ${index + 1} →`);
    main.replaceChildren(el('h1', {}, `Design ${index}`), el('div', { class: 'controls' }, prev, next), el('div', { class: 'cards' }, cards));
  }

  // ---- routing ----
  function start() {
    document.getElementById('loading')?.remove();
    if (document.body.dataset.status === '404') return notFound();
    const parts = location.pathname.split('/').filter(Boolean).map(decodeURIComponent);
    if (parts.length === 0) return studiesPage();
    if (parts[0] === 'studies' && parts.length === 2) return studyPage(parts[1]);
    if (parts[0] === 'studies' && parts.length === 4 && parts[2] === 'designs' && /^\d+$/.test(parts[3])) return designPage(parts[1], Number(parts[3]));
    return notFound();
  }
  start();
})();
