// zmpctl view: the page's own code (no dependency but uPlot, inlined beside it).
//
// The data (a <script type="application/json" id="zmpctl-data">, written by core/view) holds the
// runs: each its robot (links, joints, cells, feet), its slope, its phases and supports, and its
// log columns. This file draws the robot by the same planar forward kinematics as
// core/src/kinematics.cpp, the time plots (uPlot) and, for a comparison, the differences and the
// verdict table. Every text from the data enters the document through textContent, never as markup.
//
// Pages by kind: `pages[data.kind]` renders the kind-specific part (runs: nothing more; compare:
// differences and verdicts). A sweep page is sweep.js's own (window.zmpctlSweepPage), called
// before anything here that needs runs.
//
// The drawn geometry is readable back from the DOM: every robot group (svg g of class robot) carries
// data-t (the sample shown), data-scale (px per m), data-ox/data-oy (the ground frame's origin in
// px) and data-rot (rad, the slope: the scene is turned so that gravity points down), and every
// joint and load cell a circle (data-joint or data-cell; data-wx, data-wy; cx, cy) with its position in
// the ground frame (m) and on the screen (px): sx = ox + s(x cos r − y sin r), sy = oy − s(x sin r + y cos r).
(function () {
  'use strict';
  var SVGNS = 'http://www.w3.org/2000/svg';
  var COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2'];
  var data = JSON.parse(document.getElementById('zmpctl-data').textContent);
  var app = document.getElementById('app');
  var runs = data.runs;
  // A sweep has no runs to animate: its page is sweep.js's (inlined before this file).
  if (data.kind === 'sweep') {
    window.zmpctlSweepPage(data, app);
    document.documentElement.setAttribute('data-ready', '1');
    return;
  }
  var state = { t: 0, playing: false, speed: 1, sideBySide: false, last: null };
  var charts = [];
  var robots = [];

  // ---------------------------------------------------------------- small DOM helpers
  function el(tag, attrs, text) {
    var e = document.createElement(tag);
    if (attrs) for (var k in attrs) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  }
  function svg(tag, attrs, parent) {
    var e = document.createElementNS(SVGNS, tag);
    if (attrs) for (var k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function fmt(v, digits) {
    if (v === null || v === undefined || !isFinite(v)) return '—';
    return Number(v).toPrecision(digits || 4);
  }

  // ---------------------------------------------------------------- kinematics (core/src/kinematics.cpp)
  function rotate(v, a) {
    var c = Math.cos(a), s = Math.sin(a);
    return [c * v[0] - s * v[1], s * v[0] + c * v[1]];
  }
  // Poses of every link from the base link's pose (identity) and the paper angles theta (by joint):
  // the joint tree walked breadth-first from the base; q = sign (theta - offset); the child turns
  // by +q from its parent (−q when walked from child to parent); the anchor is the same point seen
  // from both links.
  function forwardKinematics(robot, base, theta) {
    var n = robot.links.length, poses = new Array(n), seen = new Array(n).fill(false);
    var queue = [base];
    seen[base] = true;
    poses[base] = { p: [0, 0], a: 0 };
    while (queue.length) {
      var link = queue.shift();
      for (var j = 0; j < robot.joints.length; j++) {
        var jt = robot.joints[j], other = -1;
        if (jt.parent === link) other = jt.child;
        else if (jt.child === link) other = jt.parent;
        if (other < 0 || seen[other]) continue;
        seen[other] = true;
        queue.push(other);
        var q = jt.angle_sign * (theta[j] - jt.angle_offset_rad);
        var from = poses[link];
        var a = jt.child === other ? from.a + q : from.a - q;
        var r1 = rotate(jt.anchor_m, from.a), r2 = rotate(jt.anchor_m, a);
        poses[other] = { p: [from.p[0] + r1[0] - r2[0], from.p[1] + r1[1] - r2[1]], a: a };
      }
    }
    return poses;
  }
  function apply(pose, v) {
    var r = rotate(v, pose.a);
    return [pose.p[0] + r[0], pose.p[1] + r[1]];
  }
  // The link drawn at its reference pose: the stance foot in single support (support "left" or
  // "right"), else the scenario's initial base link (the log holds joint angles, not the feet's pose).
  function baseLink(robot, support) {
    for (var i = 0; i < robot.feet.length; i++) if (robot.feet[i].side === support) return robot.feet[i].link;
    return robot.base_link;
  }
  function ankleMid(robot) {
    var x = 0;
    robot.feet.forEach(function (f) { x += robot.joints[f.ankle_joint].anchor_m[0]; });
    return robot.feet.length ? x / robot.feet.length : 0;
  }

  // ---------------------------------------------------------------- time
  function indexAt(tcol, t) {
    var lo = 0, hi = tcol.length - 1;
    if (t <= tcol[0]) return 0;
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (tcol[mid] <= t + 1e-9) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  var tMin = Infinity, tMax = -Infinity, dtMin = Infinity;
  runs.forEach(function (r) {
    var t = r.columns.t;
    tMin = Math.min(tMin, t[0]);
    tMax = Math.max(tMax, t[t.length - 1]);
    if (t.length > 1) dtMin = Math.min(dtMin, (t[t.length - 1] - t[0]) / (t.length - 1));
  });
  if (!isFinite(dtMin)) dtMin = 0.01;
  function intervalAt(list, t) {
    for (var i = 0; i < list.length; i++) if (t >= list[i].t0_s - 1e-9 && (t < list[i].t1_s || i === list.length - 1)) return list[i];
    return null;
  }

  // ---------------------------------------------------------------- header
  var header = el('header');
  header.appendChild(el('h1', null, data.title));
  var legend = el('div', { 'class': 'runs' });
  runs.forEach(function (r, i) {
    var row = el('div', { 'class': 'run', 'data-run': String(i) });
    var sw = el('span', { 'class': 'swatch' });
    sw.style.background = COLORS[i % COLORS.length];
    row.appendChild(sw);
    row.appendChild(el('b', { 'class': 'label' }, r.label));
    row.appendChild(el('span', { 'class': 'meta' },
      ' ' + (r.backend || '?') + ', slope ' + fmt(r.slope_rad, 3) + ' rad, robot ' + r.robot.name +
      (r.stride > 1 ? ', every ' + r.stride + ' of ' + r.rows_in_log + ' rows shown' : '')));
    row.appendChild(el('span', { 'class': 'now', 'data-run': String(i) }));
    if (r.description) {
      var d = el('details', { 'class': 'description' });
      d.appendChild(el('summary', null, 'description'));
      d.appendChild(el('p', null, r.description));
      row.appendChild(d);
    }
    legend.appendChild(row);
  });
  header.appendChild(legend);
  app.appendChild(header);

  // ---------------------------------------------------------------- scene
  var main = el('div', { 'class': 'main' });
  var left = el('div', { 'class': data.kind === 'compare' ? 'left' : 'left sticky' });
  var W = 560, H = 420;
  var scene = svg('svg', { 'class': 'scene', width: W, height: H, viewBox: '0 0 ' + W + ' ' + H });
  left.appendChild(scene);

  var controls = el('div', { 'class': 'controls' });
  var play = el('button', { type: 'button', 'class': 'play' }, '▶ play');
  var speed = el('select', { 'class': 'speed' });
  [0.1, 0.25, 0.5, 1, 2, 5, 10].forEach(function (s) {
    var o = el('option', { value: String(s) }, s + '×');
    if (s === 1) o.selected = true;
    speed.appendChild(o);
  });
  var slider = el('input', { type: 'range', 'class': 'scrubber', min: String(tMin), max: String(tMax), step: String(dtMin), value: String(tMin) });
  var clock = el('span', { 'class': 'clock' });
  controls.appendChild(play);
  controls.appendChild(speed);
  controls.appendChild(slider);
  controls.appendChild(clock);
  if (data.kind === 'compare' && runs.length > 1) {
    var sbs = el('label', { 'class': 'sbs' });
    var box = el('input', { type: 'checkbox' });
    sbs.appendChild(box);
    sbs.appendChild(document.createTextNode(' side by side'));
    box.addEventListener('change', function () { state.sideBySide = box.checked; layoutRobots(); draw(); });
    controls.appendChild(sbs);
  }
  left.appendChild(controls);
  left.appendChild(el('p', { 'class': 'hint' },
    'Scene turned by the slope so that gravity points down. Filled triangle: CoP; hollow: its reference; ' +
    'thick line on the ground: support polygon; arrows: load-cell forces (1 px per 0.5 N); ⊕: centre of mass. ' +
    'Plots: drag to zoom, wheel to zoom, shift+wheel to pan, double-click to reset, click to set the time.'));
  main.appendChild(left);

  // The robot's size in its reference pose (width over its cells, height to its highest joint or
  // CoM), for the scale.
  var extW = 0.05, extH = 0.05;
  runs.forEach(function (r) {
    r.robot.cells.forEach(function (c) { extW = Math.max(extW, 2 * Math.abs(c.position_m[0])); });
    r.robot.joints.forEach(function (j) { extW = Math.max(extW, 2 * Math.abs(j.anchor_m[0])); extH = Math.max(extH, j.anchor_m[1]); });
    r.robot.links.forEach(function (l) { extH = Math.max(extH, l.com_m[1]); });
  });

  function makeRobot(r, i) {
    var color = COLORS[i % COLORS.length];
    var g = svg('g', { 'class': 'robot', 'data-run': String(i), 'data-label': r.label }, scene);
    g.style.setProperty('--run-color', color);
    if (data.kind === 'compare' && i > 0) g.setAttribute('opacity', '0.6');
    var parts = {
      g: g,
      ground: svg('polygon', { 'class': 'ground' }, g),
      groundLine: svg('line', { 'class': 'ground-line' }, g),
      support: svg('line', { 'class': 'support' }, g),
      forces: [], links: [], joints: [], cells: [], feet: [],
      plumb: svg('line', { 'class': 'plumb' }, g),
      com: svg('circle', { 'class': 'com', r: 5 }, g),
      cop: svg('polygon', { 'class': 'cop' }, g),
      copRef: svg('polygon', { 'class': 'cop-ref' }, g),
      text: svg('text', { 'class': 'phase-text' }, g)
    };
    r.robot.cells.forEach(function (c) { parts.forces.push(svg('line', { 'class': 'force', 'data-cell': c.name, 'marker-end': 'url(#arrow)' }, g)); });
    r.robot.links.forEach(function (l) { parts.links.push(svg('polyline', { 'class': 'link', 'data-link': l.name }, g)); });
    r.robot.feet.forEach(function (f) { parts.feet.push(svg('line', { 'class': 'foot', 'data-foot': f.name }, g)); });
    r.robot.joints.forEach(function (j) { parts.joints.push(svg('circle', { 'class': 'joint', 'data-joint': j.name, r: 4 }, g)); });
    r.robot.cells.forEach(function (c) { parts.cells.push(svg('circle', { 'class': 'cell', 'data-cell': c.name, r: 2.5 }, g)); });
    return parts;
  }
  var defs = svg('defs', null, scene);
  var marker = svg('marker', { id: 'arrow', viewBox: '0 0 10 10', refX: '9', refY: '5', markerWidth: '6', markerHeight: '6', orient: 'auto-start-reverse' }, defs);
  svg('path', { d: 'M 0 0 L 10 5 L 0 10 z', 'class': 'arrow-head' }, marker);
  runs.forEach(function (r, i) { robots.push(makeRobot(r, i)); });

  function layoutRobots() {
    var n = runs.length, side = state.sideBySide && n > 1;
    var panel = side ? W / n : W;
    var s = Math.min(panel * 0.6 / extW, H * 0.55 / extH);
    robots.forEach(function (rb, i) {
      rb.scale = s;
      rb.ox = side ? panel * (i + 0.5) : W / 2;
      rb.oy = H * 0.72;
      rb.rot = runs[i].slope_rad;
      rb.g.setAttribute('data-scale', String(s));
      rb.g.setAttribute('data-ox', String(rb.ox));
      rb.g.setAttribute('data-oy', String(rb.oy));
      rb.g.setAttribute('data-rot', String(rb.rot));
    });
  }
  function toScreen(rb, p) {
    var c = Math.cos(rb.rot), s = Math.sin(rb.rot);
    return [rb.ox + rb.scale * (c * p[0] - s * p[1]), rb.oy - rb.scale * (s * p[0] + c * p[1])];
  }
  function pts(rb, list) {
    return list.map(function (p) { var q = toScreen(rb, p); return q[0].toFixed(2) + ',' + q[1].toFixed(2); }).join(' ');
  }
  function setLine(e, a, b) {
    e.setAttribute('x1', a[0]); e.setAttribute('y1', a[1]); e.setAttribute('x2', b[0]); e.setAttribute('y2', b[1]);
  }
  // A triangle with its tip on the ground at x: below the ground (the CoP) or above it (its reference).
  function marker3(rb, x, above) {
    var p = toScreen(rb, [x, 0]), c = Math.cos(rb.rot), s = Math.sin(rb.rot);
    var tg = [c, -s], nm = [-s, -c], k = above ? 12 : -12;  // screen directions of the ground frame's x and y
    var base = [p[0] + k * nm[0], p[1] + k * nm[1]];
    return [p, [base[0] + 7 * tg[0], base[1] + 7 * tg[1]], [base[0] - 7 * tg[0], base[1] - 7 * tg[1]]]
      .map(function (q) { return q[0].toFixed(2) + ',' + q[1].toFixed(2); }).join(' ');
  }

  function drawRobot(rb, r) {
    var cols = r.columns, i = indexAt(cols.t, state.t), robot = r.robot;
    var theta = robot.joints.map(function (j) { return cols['q.' + j.name][i]; });
    var support = r.support_names[r.support_code[i]];
    var base = baseLink(robot, support);
    var poses = forwardKinematics(robot, base, theta);
    rb.g.setAttribute('data-t', String(cols.t[i]));
    rb.g.setAttribute('data-index', String(i));
    rb.g.setAttribute('data-base', robot.links[base].name);
    rb.g.setAttribute('data-support', support);
    // ground (the x axis of the ground frame) and the support polygon on it
    setLine(rb.groundLine, toScreen(rb, [-2, 0]), toScreen(rb, [2, 0]));
    rb.ground.setAttribute('points', pts(rb, [[-2, 0], [2, 0], [2, -1], [-2, -1]]));
    var cellW = robot.cells.map(function (c) { return apply(poses[c.link], c.position_m); });
    var loaded = robot.feet.filter(function (f) {
      return support === 'double' || support === f.side || (support === 'single' && robot.feet.length === 1);
    });
    if (loaded.length) {
      var xs = [];
      loaded.forEach(function (f) { xs.push(cellW[f.inner_cell][0], cellW[f.outer_cell][0]); });
      var x0 = Math.min.apply(null, xs), x1 = Math.max.apply(null, xs);
      setLine(rb.support, toScreen(rb, [x0, 0]), toScreen(rb, [x1, 0]));
      rb.support.setAttribute('data-x0', String(x0));
      rb.support.setAttribute('data-x1', String(x1));
      rb.support.style.display = '';
    } else {
      rb.support.style.display = 'none';
    }
    // links: through their joints' anchors (a link with one joint: to its CoM and on)
    robot.links.forEach(function (l, li) {
      var p = [];
      robot.joints.forEach(function (j) { if (j.parent === li || j.child === li) p.push(apply(poses[li], j.anchor_m)); });
      var isFoot = robot.feet.some(function (f) { return f.link === li; });
      if (p.length < 2 && !isFoot) p.push(apply(poses[li], l.com_m));  // a link on one joint: a rod to its CoM
      rb.links[li].setAttribute('points', pts(rb, p));
    });
    robot.joints.forEach(function (j, ji) {
      var w = apply(poses[j.child], j.anchor_m), s = toScreen(rb, w), e = rb.joints[ji];
      e.setAttribute('cx', s[0].toFixed(3)); e.setAttribute('cy', s[1].toFixed(3));
      e.setAttribute('data-wx', w[0].toPrecision(9)); e.setAttribute('data-wy', w[1].toPrecision(9));
    });
    robot.feet.forEach(function (f, fi) {
      setLine(rb.feet[fi], toScreen(rb, cellW[f.outer_cell]), toScreen(rb, cellW[f.inner_cell]));
    });
    robot.cells.forEach(function (c, ci) {
      var s = toScreen(rb, cellW[ci]), e = rb.cells[ci];
      e.setAttribute('cx', s[0].toFixed(3)); e.setAttribute('cy', s[1].toFixed(3));
      e.setAttribute('data-wx', cellW[ci][0].toPrecision(9)); e.setAttribute('data-wy', cellW[ci][1].toPrecision(9));
      var f = cols['f.' + c.name] ? cols['f.' + c.name][i] : null;
      var arrow = rb.forces[ci];
      if (f === null || !isFinite(f) || Math.abs(f) < 0.05) { arrow.style.display = 'none'; return; }
      arrow.style.display = '';
      var len = f * 2 / rb.scale; // 2 px per N
      setLine(arrow, toScreen(rb, [cellW[ci][0], cellW[ci][1] - len]), s);
      arrow.setAttribute('data-f', String(f));
    });
    // centre of mass and its line along gravity to the ground (its static CoP)
    var m = 0, cx = 0, cy = 0;
    robot.links.forEach(function (l, li) { var c = apply(poses[li], l.com_m); m += l.mass_kg; cx += l.mass_kg * c[0]; cy += l.mass_kg * c[1]; });
    cx /= m; cy /= m;
    var cs = toScreen(rb, [cx, cy]);
    rb.com.setAttribute('cx', cs[0]); rb.com.setAttribute('cy', cs[1]);
    rb.com.setAttribute('data-wx', String(cx)); rb.com.setAttribute('data-wy', String(cy));
    setLine(rb.plumb, cs, toScreen(rb, [cx - cy * Math.tan(r.slope_rad), 0]));
    var mid = ankleMid(robot);
    var cop = cols.cop[i], ref = cols.cop_ref[i];
    rb.cop.style.display = cop === null ? 'none' : '';
    if (cop !== null) rb.cop.setAttribute('points', marker3(rb, mid + cop, false));
    rb.copRef.style.display = ref === null ? 'none' : '';
    if (ref !== null) rb.copRef.setAttribute('points', marker3(rb, mid + ref, true));
    var ph = intervalAt(r.phases, cols.t[i]);
    var label = runs.length > 1 ? r.label + ': ' : '';
    rb.text.textContent = label + (ph ? ph.name : '') + ' (' + support + ')';
    rb.text.setAttribute('x', rb.ox);
    rb.text.setAttribute('y', String(24 + (state.sideBySide ? 0 : 18 * runs.indexOf(r))));
    var now = legend.querySelector('.now[data-run="' + runs.indexOf(r) + '"]');
    now.textContent = ' — phase ' + (ph ? ph.name : '?') + ', support ' + support + ', CoP ' + fmt(cop === null ? null : cop * 1000, 3) + ' mm, φ ' + fmt(cols.phi[i], 3) + ' rad';
  }

  // ---------------------------------------------------------------- plots
  var right = el('div', { 'class': 'right' });
  main.appendChild(right);
  app.appendChild(main);
  var syncing = false;
  function shadePhases(u) {
    var r0 = runs[0], ctx = u.ctx, top = u.bbox.top, h = u.bbox.height;
    ctx.save();
    r0.supports.forEach(function (s) {
      if (s.name !== 'left' && s.name !== 'right') return;  // single support of a biped (a one-foot robot is always on its foot)
      var x0 = u.valToPos(s.t0_s, 'x', true), x1 = u.valToPos(s.t1_s, 'x', true);
      ctx.fillStyle = s.name === 'right' ? 'rgba(214,39,40,0.09)' : 'rgba(31,119,180,0.10)';
      ctx.fillRect(x0, top, x1 - x0, h);
    });
    ctx.strokeStyle = 'rgba(0,0,0,0.18)';
    ctx.setLineDash([4, 4]);
    r0.phases.forEach(function (p, k) {
      if (k === 0) return;
      var x = u.valToPos(p.t0_s, 'x', true);
      ctx.beginPath(); ctx.moveTo(x, top); ctx.lineTo(x, top + h); ctx.stroke();
    });
    ctx.restore();
  }
  function cursorLine(u) {
    var line = el('div', { 'class': 'time-cursor' });
    u.over.appendChild(line);
    u.zmpctlCursor = line;
  }
  function placeCursor(u) {
    if (!u.zmpctlCursor) return;
    var x = u.valToPos(state.t, 'x');
    u.zmpctlCursor.style.display = x >= 0 && x <= u.over.clientWidth ? '' : 'none';
    u.zmpctlCursor.style.left = x + 'px';
  }
  function interactions(u) {
    var down = null;
    u.over.addEventListener('mousedown', function (e) { down = [e.clientX, e.clientY]; });
    u.over.addEventListener('mouseup', function (e) {
      if (down && Math.abs(e.clientX - down[0]) < 3 && Math.abs(e.clientY - down[1]) < 3) {
        setTime(u.posToVal(e.offsetX, 'x'));
      }
      down = null;
    });
    u.over.addEventListener('wheel', function (e) {
      e.preventDefault();
      var min = u.scales.x.min, max = u.scales.x.max, span = max - min;
      if (e.shiftKey) {
        var d = span * 0.1 * (e.deltaY > 0 ? 1 : -1);
        u.setScale('x', { min: min + d, max: max + d });
        return;
      }
      var at = u.posToVal(e.offsetX, 'x'), k = e.deltaY > 0 ? 1.25 : 0.8;
      u.setScale('x', { min: at - (at - min) * k, max: at + (max - at) * k });
    }, { passive: false });
  }
  function syncScales(u, key) {
    if (key !== 'x' || syncing) return;
    syncing = true;
    charts.forEach(function (c) { if (c !== u && c.scales.x) c.setScale('x', { min: u.scales.x.min, max: u.scales.x.max }); });
    syncing = false;
    charts.forEach(placeCursor);
  }
  // yLabel: the quantity and its unit, "CoP (m)"; the y axis is axes.js's (3 to 7 labelled ticks over the data).
  function chartOpts(title, yLabel, series, width, height, extra) {
    var o = {
      title: title, width: width, height: height,
      cursor: { sync: { key: 'zmpctl' }, drag: { x: true, y: false } },
      scales: { x: { time: false }, y: window.zmpctlAxes.yScale() },
      axes: [{ label: 't (s)' }, window.zmpctlAxes.yAxis(yLabel)],
      series: [{ label: 't (s)' }].concat(series),
      hooks: { drawClear: [shadePhases], init: [cursorLine, interactions], setScale: [syncScales],
        draw: [placeCursor, window.zmpctlAxes.expose] }
    };
    if (extra) for (var k in extra) o[k] = extra[k];
    return o;
  }
  // The plots' size: 220 px of canvas (some 170 px of plot between the title and the time axis).
  var CHART_HEIGHT = 220;
  function addChart(parent, title, yLabel, pick, width) {
    // pick(run) -> [{label, values, dash}] ; one table per run, joined on time
    var tables = [], series = [];
    runs.forEach(function (r, i) {
      var cols = pick(r);
      if (!cols.length) return;
      tables.push([r.columns.t].concat(cols.map(function (c) { return c.values; })));
      cols.forEach(function (c, k) {
        series.push({
          label: (runs.length > 1 ? r.label + ': ' : '') + c.label,
          stroke: c.color || COLORS[i % COLORS.length], width: c.width || 1.5, dash: c.dash, spanGaps: false,
          value: function (u, v) { return fmt(v, 4); }
        });
      });
    });
    if (!tables.length) return null;
    var holder = el('div', { 'class': 'chart', 'data-chart': title });
    parent.appendChild(holder);
    var u = new uPlot(chartOpts(title, yLabel, series, width || 620, CHART_HEIGHT), uPlot.join(tables), holder);
    charts.push(u);
    return u;
  }
  var SHADES = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2'];
  function perJoint(prefix) {
    return function (r) {
      var out = [];
      (prefix === 'f.' ? r.robot.cells : r.robot.joints).forEach(function (j, k) {
        var c = r.columns[prefix + j.name];
        if (c) out.push({ label: prefix + j.name, values: c, color: runs.length > 1 ? COLORS[runs.indexOf(r) % COLORS.length] : SHADES[k % SHADES.length],
          dash: runs.length > 1 ? [[], [6, 3], [2, 2], [8, 2, 2, 2]][k % 4] : undefined });
      });
      return out;
    };
  }
  addChart(right, 'CoP and its reference', 'CoP (m)', function (r) {
    var c = COLORS[runs.indexOf(r) % COLORS.length];
    return [{ label: 'cop', values: r.columns.cop, color: c }, { label: 'cop_ref', values: r.columns.cop_ref, color: c, dash: [6, 4], width: 1 }];
  });
  addChart(right, 'sway angle φ', 'φ (rad)', function (r) { return [{ label: 'phi', values: r.columns.phi }]; });
  addChart(right, 'CoM x', 'CoM x (m)', function (r) { return [{ label: 'com_x', values: r.columns.com_x }]; });
  addChart(right, 'joint torques τ', 'τ (N·m)', perJoint('tau.'));
  addChart(right, 'load-cell forces f', 'f (N)', perJoint('f.'));

  // ---------------------------------------------------------------- kind-specific parts
  var pages = {
    runs: function () {},
    compare: function () { renderCompare(data.compare); }
  };

  function renderCompare(c) {
    var sec = el('section', { 'class': 'compare' });
    sec.appendChild(el('h2', null, 'Differences between the engines'));
    sec.appendChild(el('p', { 'class': 'hint' },
      'A − B against time; shaded: the tolerance band ±max(floor, k·E_A, k·E_B) with k = ' + c.band_factor +
      ' and E the engine\'s own step-size error (|run(h) − run(h/2)|, running maximum), as zmpctl compare judged. ' +
      'Scenario ' + c.scenario + (c.overrides.length ? ', --set ' + c.overrides.join(' --set ') : '') + '.'));
    var signals = [];
    c.differences.forEach(function (d) { if (signals.indexOf(d.signal) < 0) signals.push(d.signal); });
    var pick = el('select', { 'class': 'signal' });
    signals.forEach(function (s) { pick.appendChild(el('option', { value: s }, s)); });
    var lab = el('label', null, 'signal ');
    lab.appendChild(pick);
    sec.appendChild(lab);
    var plots = el('div', { 'class': 'diff-plots' });
    sec.appendChild(plots);
    var diffCharts = [];
    function showSignal(s) {
      pick.value = s;
      diffCharts.forEach(function (u) { charts.splice(charts.indexOf(u), 1); u.destroy(); });
      diffCharts = [];
      plots.textContent = '';
      c.differences.filter(function (d) { return d.signal === s; }).forEach(function (d) {
        var holder = el('div', { 'class': 'chart diff', 'data-pair': d.a + ' vs ' + d.b, 'data-signal': d.signal });
        plots.appendChild(holder);
        var lo = d.band.map(function (b) { return b === null ? null : -b; });
        var title = d.a + ' − ' + d.b + ': ' + d.signal + (d.first_exit_t_s === null ? ' (inside the band)' : ' (leaves the band at t = ' + fmt(d.first_exit_t_s, 5) + ' s)');
        var u = new uPlot(chartOpts(title, 'A − B' + (d.unit ? ' (' + d.unit + ')' : ''), [
          { label: 'A − B', stroke: '#222', width: 1.5, value: function (u, v) { return fmt(v, 4); } },
          { label: '+band', stroke: 'rgba(44,160,44,0.7)', width: 1, value: function (u, v) { return fmt(v, 3); } },
          { label: '−band', stroke: 'rgba(44,160,44,0.7)', width: 1, value: function (u, v) { return fmt(v, 3); } }
        ], 540, CHART_HEIGHT, { bands: [{ series: [2, 3], fill: 'rgba(44,160,44,0.15)' }] }), [d.t, d.diff, d.band, lo], holder);
        charts.push(u);
        diffCharts.push(u);
        u.setScale('x', { min: charts[0].scales.x.min, max: charts[0].scales.x.max });
      });
    }
    pick.addEventListener('change', function () { showSignal(pick.value); });
    showSignal(signals.indexOf('cop') >= 0 ? 'cop' : signals[0]);
    state.showSignal = showSignal;

    sec.appendChild(el('h2', null, 'Verdicts'));
    var table = el('table', { 'class': 'verdicts' });
    var head = el('tr');
    ['A', 'B', 'signal', 'verdict', 'normalised RMS', 'max |A − B|', 'first leaves the band'].forEach(function (h) { head.appendChild(el('th', null, h)); });
    table.appendChild(head);
    c.verdicts.forEach(function (v) {
      var tr = el('tr', { 'class': v.verdict });
      [v.a, v.b, v.signal, v.verdict, fmt(v.nrms, 3), fmt(v.max_abs, 3) + ' ' + v.unit].forEach(function (x) { tr.appendChild(el('td', null, x)); });
      var td = el('td');
      if (v.first_exit_t_s !== null && v.first_exit_t_s !== undefined) {
        var a = el('a', { href: '#t=' + v.first_exit_t_s + '&signal=' + encodeURIComponent(v.signal), 'class': 'jump' }, 't = ' + fmt(v.first_exit_t_s, 5) + ' s');
        td.appendChild(a);
      } else {
        td.textContent = '—';
      }
      tr.appendChild(td);
      table.appendChild(tr);
    });
    sec.appendChild(table);
    if (c.notes && c.notes.length) {
      var ul = el('ul', { 'class': 'notes' });
      c.notes.forEach(function (n) { ul.appendChild(el('li', null, n)); });
      sec.appendChild(ul);
    }
    left.appendChild(sec);  // under the scene, beside the plots
  }
  (pages[data.kind] || function () { throw new Error('unknown page kind ' + data.kind); })();

  // ---------------------------------------------------------------- animation
  function draw() {
    robots.forEach(function (rb, i) { drawRobot(rb, runs[i]); });
    slider.value = String(state.t);
    clock.textContent = 't = ' + state.t.toFixed(3) + ' s';
    charts.forEach(placeCursor);
  }
  function setTime(t) {
    state.t = Math.max(tMin, Math.min(tMax, t));
    draw();
  }
  function frame(now) {
    if (!state.playing) return;
    if (state.last !== null) {
      var t = state.t + (now - state.last) / 1000 * state.speed;
      if (t >= tMax) { t = tMax; state.playing = false; play.textContent = '▶ play'; }
      setTime(t);
    }
    state.last = now;
    if (state.playing) requestAnimationFrame(frame);
  }
  play.addEventListener('click', function () {
    state.playing = !state.playing;
    play.textContent = state.playing ? '❚❚ pause' : '▶ play';
    if (state.playing) {
      if (state.t >= tMax) state.t = tMin;
      state.last = null;
      requestAnimationFrame(frame);
    }
  });
  speed.addEventListener('change', function () { state.speed = Number(speed.value); });
  slider.addEventListener('input', function () { setTime(Number(slider.value)); });
  // #t=12.5 (and, on a comparison, &signal=cop): that time, paused; the verdict links use it.
  function fromHash() {
    var h = location.hash.replace(/^#/, ''), t = null, sig = null;
    h.split('&').forEach(function (kv) {
      var p = kv.split('=');
      if (p[0] === 't' && p[1] !== undefined && isFinite(Number(p[1]))) t = Number(p[1]);
      if (p[0] === 'signal' && p[1]) sig = decodeURIComponent(p[1]);
    });
    if (sig && state.showSignal) {
      state.showSignal(sig);
      var plots = document.querySelector('.diff-plots');
      if (plots && plots.scrollIntoView) plots.scrollIntoView();
    }
    if (t !== null) { state.playing = false; play.textContent = '▶ play'; setTime(t); }
  }
  window.addEventListener('hashchange', fromHash);
  layoutRobots();
  setTime(tMin);
  fromHash();
  document.documentElement.setAttribute('data-t-requested', String(state.t));
  document.documentElement.setAttribute('data-ready', '1');
})();
