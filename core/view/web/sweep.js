// zmpctl view: the sweep page (a directory of `zmpctl sweep`: sweep.json and results.csv, embedded
// by core/view/src/view_sweep_data.cpp). viewer.js calls window.zmpctlSweepPage(data, app) for a
// page of kind "sweep".
//
// - 2-D grid: per backend a heatmap (SVG) of fell, settle time, the stability margin and the spec's
//   own metrics; the cross-engine agreement map with two or more backends; the analytic stability
//   boundary of a cop_balance gain axis (sweep.json "analytic_boundary") drawn over every heatmap and
//   listed against the simulated one.
// - 1-D grid: each metric against the swept value, one series per backend (uPlot).
// - Monte Carlo: the outcomes per backend and a scatter of a metric over each sampled key (uPlot).
// - Every kind: the table of runs; hover or click a cell or row for the run's swept values, status,
//   exit code and first error line; a kept run (runs/<id>/view.html) is a link.
//
// Readable back from the DOM: every heatmap cell is a <rect class="hm-cell"> with data-backend,
// data-metric, data-x, data-y (the swept values) and data-value (the results.csv cells as written);
// every heatmap <svg class="heatmap"> states its axes' linear maps (data-x-min/max with
// data-x-px-min/max at the centres of the extreme cells, the same for y), and the boundary is a
// <polyline class="boundary"> through <circle class="boundary-point" data-other data-gain cx cy>.
// Every text from the data enters the document through textContent or setAttribute, never as markup.
(function () {
  'use strict';
  var SVGNS = 'http://www.w3.org/2000/svg';
  var COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2'];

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
  function num(s) {
    if (s === null || s === undefined || s === '') return NaN;
    return Number(s);
  }
  function fmt(v, digits) {
    return isFinite(v) ? Number(v).toPrecision(digits || 4) : '—';
  }
  // A results.csv cell for the table: a number with a fractional part or an exponent to @p digits
  // significant digits, trailing zeros dropped (0.0014276891600000091 as 0.001428, 2.0 as 2); an
  // integer (index, exit code, fell, a count) and any text (nan, a status, an error line) as written.
  function cellText(cell, digits) {
    if (typeof cell !== 'string' || !/^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/.test(cell) || /^[-+]?\d+$/.test(cell)) return cell;
    var v = Number(cell);
    if (!isFinite(v)) return cell;
    var p = v.toPrecision(digits);
    if (p.indexOf('e') >= 0) return p.replace(/\.?0+e/, 'e');  // 1.250e-7 as 1.25e-7
    return p.indexOf('.') >= 0 ? p.replace(/0+$/, '').replace(/\.$/, '') : p;
  }
  // Linear interpolation between colour stops [[r,g,b],...] at u in [0, 1].
  function ramp(stops, u) {
    u = Math.max(0, Math.min(1, u));
    var k = Math.min(stops.length - 2, Math.floor(u * (stops.length - 1))), f = u * (stops.length - 1) - k;
    var c = [0, 1, 2].map(function (i) { return Math.round(stops[k][i] + f * (stops[k + 1][i] - stops[k][i])); });
    return 'rgb(' + c.join(',') + ')';
  }
  var VIRIDIS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];

  window.zmpctlSweepPage = function (data, app) {
    var s = data.sweep, cols = s.columns, rows = s.rows, pages = s.pages;
    function ci(name) { return cols.indexOf(name); }
    var C = { id: ci('run_id'), index: ci('index'), backend: ci('backend'), status: ci('status'), exit: ci('exit_code'), error: ci('error') };
    var backends = s.backends.slice();
    rows.forEach(function (r) { if (backends.indexOf(r[C.backend]) < 0) backends.push(r[C.backend]); });
    function outcome(r) {
      var st = r[C.status];
      return st === 'fell' ? 'fall' : (st === 'ok' || st === 'unmet') ? 'stand' : 'failed';
    }

    // ---------------------------------------------------------------- header, details
    var header = el('header');
    header.appendChild(el('h1', null, data.title));
    if (s.description) header.appendChild(el('p', { 'class': 'description' }, s.description));
    var byStatus = {};
    rows.forEach(function (r) { byStatus[r[C.status]] = (byStatus[r[C.status]] || 0) + 1; });
    header.appendChild(el('p', { 'class': 'meta' },
      'Scenario ' + s.scenario + ' on ' + backends.join(', ') + '; ' + rows.length + ' runs in results.csv' +
      (s.totals && s.totals.runs !== undefined ? ' of ' + s.totals.runs : '') + ' (' +
      Object.keys(byStatus).sort().map(function (k) { return k + ' ' + byStatus[k]; }).join(', ') + ')' +
      (s.interrupted ? '; the sweep was interrupted' : '') + '.'));
    (s.notes || []).forEach(function (n) { header.appendChild(el('p', { 'class': 'note' }, n)); });
    app.appendChild(header);
    var details = el('div', { 'class': 'sweep-details', id: 'sweep-details' }, 'Hover over or click a cell or a row of the table for its run.');
    app.appendChild(details);

    function describe(i) {
      var r = rows[i], lines = [];
      lines.push('run ' + r[C.index] + ' (' + r[C.id] + ') on ' + r[C.backend]);
      s.value_columns.forEach(function (k) { var c = ci(k); if (c >= 0) lines.push(k + ' = ' + r[c]); });
      lines.push('status ' + r[C.status] + ', exit code ' + r[C.exit]);
      ['fell', 'fall_time_s', 'settle_time_s', 'min_margin_single_m'].concat(s.spec_metrics).forEach(function (m) {
        var c = ci(m);
        if (c >= 0 && r[c] !== 'nan') lines.push(m + ' = ' + r[c]);
      });
      if (r[C.error]) lines.push('first error line: ' + r[C.error]);
      lines.push(pages[i] ? 'run kept: click to open ' + pages[i]
        : 'run not kept (a finished run\'s folder is removed; zmpctl sweep --keep-runs keeps every run)');
      return lines;
    }
    function showDetails(i) {
      details.textContent = '';
      describe(i).forEach(function (l) { details.appendChild(el('div', null, l)); });
      if (pages[i]) {
        var a = el('a', { href: pages[i], 'class': 'run-link' }, 'open the run');
        details.appendChild(a);
      }
      details.setAttribute('data-run', rows[i][C.index]);
    }

    // Metrics worth a heatmap or a plot: those with at least one finite value.
    var metrics = ['fell', 'settle_time_s', 'min_margin_single_m'].concat(s.spec_metrics).filter(function (m, k, all) {
      var c = ci(m);
      return all.indexOf(m) === k && c >= 0 && rows.some(function (r) { return isFinite(num(r[c])); });
    });

    var main = el('div', { 'class': 'sweep' });
    app.appendChild(main);
    var ngrid = s.grid.length;
    if (ngrid === 2 && !s.samples) grid2(main);
    else if (ngrid === 1 && !s.samples) grid1(main);
    if (s.samples > 0) monteCarlo(main);
    runsTable(main);

    // ---------------------------------------------------------------- 2-D grid
    // The map of one axis: linear in the value when every value is a number (cells centred on their
    // values), else by index.
    function axisMap(values, pxFrom, pxTo) {
      var numeric = values.every(function (v) { return typeof v === 'number'; });
      var lo = numeric ? Math.min.apply(null, values) : 0, hi = numeric ? Math.max.apply(null, values) : values.length - 1;
      var f = function (v) {
        var u = numeric ? v : values.indexOf(v);
        return hi > lo ? pxFrom + (u - lo) / (hi - lo) * (pxTo - pxFrom) : (pxFrom + pxTo) / 2;
      };
      // A cell's extent: half way to its neighbours (the outer cells as wide as their inner half).
      var centres = values.map(f), order = centres.slice().sort(function (a, b) { return a - b; });
      var extent = function (k) {
        var c = centres[k], j = order.indexOf(c), prev = j > 0 ? order[j - 1] : null, next = j + 1 < order.length ? order[j + 1] : null;
        var h0 = prev !== null ? (c - prev) / 2 : next !== null ? (next - c) / 2 : Math.abs(pxTo - pxFrom) / 2 || 20;
        var h1 = next !== null ? (next - c) / 2 : h0;
        if (prev === null && next !== null) h0 = h1;
        return [c - h0, c + h1];
      };
      var ext = values.map(function (v, k) { return extent(k); });
      return { f: f, lo: lo, hi: hi, numeric: numeric, pxLo: f(lo), pxHi: f(hi), extent: extent,
        edges: [Math.min.apply(null, ext.map(function (e) { return e[0]; })), Math.max.apply(null, ext.map(function (e) { return e[1]; }))] };
    }
    function valueIndex(values, cell) {
      for (var k = 0; k < values.length; k++) {
        if (typeof values[k] === 'number' ? num(cell) === values[k] : String(values[k]) === cell) return k;
      }
      return -1;
    }
    function grid2(parent) {
      var gx = s.grid[0], gy = s.grid[1], cx = ci(gx.key), cy = ci(gy.key);
      var nx = gx.values.length, ny = gy.values.length;
      var cw = Math.max(14, Math.min(56, 520 / nx)), ch = Math.max(10, Math.min(40, 380 / ny));
      var L = 78, T = 28, R = 16, B = 52, W = L + nx * cw + R, H = T + ny * ch + B;
      var mx = axisMap(gx.values, L + cw / 2, L + nx * cw - cw / 2);
      var my = axisMap(gy.values, T + ny * ch - ch / 2, T + ch / 2);  // upwards
      var bnd = s.boundary && s.boundary.rows ? s.boundary : null;

      function frame(title, cls) {
        var holder = el('div', { 'class': 'heatmap-holder' });
        holder.appendChild(el('h3', null, title));
        var g = svg('svg', { 'class': 'heatmap ' + cls, width: W, height: H, viewBox: '0 0 ' + W + ' ' + H,
          'data-x-key': gx.key, 'data-y-key': gy.key,
          'data-x-min': String(mx.lo), 'data-x-max': String(mx.hi), 'data-x-px-min': String(mx.pxLo), 'data-x-px-max': String(mx.pxHi),
          'data-y-min': String(my.lo), 'data-y-max': String(my.hi), 'data-y-px-min': String(my.pxLo), 'data-y-px-max': String(my.pxHi) });
        holder.appendChild(g);
        var every = Math.max(1, Math.ceil(nx / 12));
        // A long value (a robot file's path) by its last part, in full as the tooltip.
        function tick(attrs, v, room) {
          var t = svg('text', attrs, g), full = String(v), shown = full;
          if (shown.length > room) shown = shown.slice(shown.lastIndexOf('/') + 1);
          if (shown.length > room) shown = shown.slice(0, room - 1) + '…';
          t.textContent = shown;
          svg('title', null, t).textContent = full;
        }
        gx.values.forEach(function (v, k) {
          if (!(k % every)) tick({ x: mx.f(v), y: T + ny * ch + 14, 'class': 'tick', 'text-anchor': 'middle' }, v, Math.max(4, Math.floor(cw * every / 6)));
        });
        var everyY = Math.max(1, Math.ceil(ny / 14));
        gy.values.forEach(function (v, k) {
          if (!(k % everyY)) tick({ x: L - 6, y: my.f(v) + 4, 'class': 'tick', 'text-anchor': 'end' }, v, 11);
        });
        svg('text', { x: L + nx * cw / 2, y: H - 8, 'class': 'axis-title', 'text-anchor': 'middle' }, g).textContent = gx.key;
        var yt = svg('text', { x: 12, y: T + ny * ch / 2, 'class': 'axis-title', 'text-anchor': 'middle',
          transform: 'rotate(-90 12 ' + (T + ny * ch / 2) + ')' }, g);
        var fit = Math.floor((ny * ch + 20) / 6.5);
        yt.textContent = gy.key.length > fit ? '…' + gy.key.slice(-(fit - 1)) : gy.key;
        svg('title', null, yt).textContent = gy.key;
        parent.appendChild(holder);
        return { holder: holder, g: g };
      }
      function cellRect(g, r, i, attrs, fill) {
        var xk = valueIndex(gx.values, r[cx]), yk = valueIndex(gy.values, r[cy]);
        if (xk < 0 || yk < 0) return null;
        var parentNode = g;
        if (pages[i]) parentNode = svg('a', { href: pages[i], 'class': 'run-link', 'data-run-id': r[C.id] }, g);
        var ex = mx.extent(xk), ey = my.extent(yk);
        var rect = svg('rect', { x: ex[0].toFixed(3), y: ey[0].toFixed(3), width: (ex[1] - ex[0]).toFixed(3), height: (ey[1] - ey[0]).toFixed(3), fill: fill,
          'data-x': r[cx], 'data-y': r[cy], 'data-run': r[C.index], 'data-run-id': r[C.id], 'data-status': r[C.status],
          'data-exit-code': r[C.exit], 'data-kept': pages[i] ? '1' : '0' }, parentNode);
        for (var k in attrs) rect.setAttribute(k, attrs[k]);
        svg('title', null, rect).textContent = describe(i).join('\n');
        rect.addEventListener('mouseenter', function () { showDetails(i); });
        rect.addEventListener('click', function () { showDetails(i); });
        return rect;
      }
      function drawBoundary(g) {
        if (!bnd) return;
        var gainIsY = bnd.gain_axis === 1, pts = [];
        var line = svg('polyline', { 'class': 'boundary', 'data-gain-key': bnd.gain_key, 'data-stable': bnd.stable }, null);
        bnd.rows.forEach(function (br) {
          if (typeof br.analytic !== 'number') return;
          var x = gainIsY ? mx.f(br.other) : mx.f(br.analytic), y = gainIsY ? my.f(br.analytic) : my.f(br.other);
          pts.push([x, y, br]);
        });
        if (!pts.length) return;
        // Through every row's point, and on to the grid's edges along the other axis.
        pts.sort(function (a, b) { return gainIsY ? a[0] - b[0] : a[1] - b[1]; });
        var ends = gainIsY ? mx.edges : my.edges, first = pts[0], last = pts[pts.length - 1], path = pts.slice();
        if (gainIsY) { path.unshift([ends[0], first[1]]); path.push([ends[1], last[1]]); }
        else { path.unshift([first[0], ends[0]]); path.push([last[0], ends[1]]); }
        line.setAttribute('points', path.map(function (p) { return p[0].toFixed(3) + ',' + p[1].toFixed(3); }).join(' '));
        g.appendChild(line);
        svg('title', null, line).textContent = 'analytic stability boundary of ' + bnd.gain_key + ' by (5)-(7): stable ' + bnd.stable;
        pts.forEach(function (p) {
          var c = svg('circle', { 'class': 'boundary-point', r: 3, cx: p[0].toFixed(3), cy: p[1].toFixed(3),
            'data-other': String(p[2].other), 'data-gain': String(p[2].analytic) }, g);
          svg('title', null, c).textContent = bnd.other_key + ' = ' + p[2].other + ': analytic ' + bnd.gain + ' = ' + fmt(p[2].analytic, 5) +
            ' (stable ' + p[2].stable + ')';
        });
      }
      var sec = el('section', { 'class': 'heatmaps' });
      sec.appendChild(el('h2', null, 'Heatmaps over ' + gx.key + ' × ' + gy.key));
      if (bnd) sec.appendChild(el('p', { 'class': 'hint' },
        'Black line: the analytic stability boundary of ' + bnd.gain_key + ' by the paper\'s conditions (5)-(7) on the plant ' +
        'zmpctl analyze linearises from each row\'s scenario; stable ' + bnd.stable + ' it.'));
      sec.appendChild(el('p', { 'class': 'hint' }, 'Grey: no value (nan; e.g. no settle time for a run that fell). A cell with a link opens its kept run.'));
      parent.appendChild(sec);
      metrics.forEach(function (m) {
        var c = ci(m), vals = rows.map(function (r) { return num(r[c]); }).filter(isFinite);
        var lo = Math.min.apply(null, vals), hi = Math.max.apply(null, vals);
        backends.forEach(function (b) {
          var f = frame(m + ' on ' + b, 'metric');
          f.g.setAttribute('data-metric', m);
          f.g.setAttribute('data-backend', b);
          rows.forEach(function (r, i) {
            if (r[C.backend] !== b) return;
            var v = num(r[c]), fill;
            if (!isFinite(v)) fill = '#d9d9d9';
            else if (m === 'fell') fill = v > 0.5 ? '#d6604d' : '#4393c3';
            else fill = ramp(VIRIDIS, hi > lo ? (v - lo) / (hi - lo) : 0.5);
            cellRect(f.g, r, i, { 'class': 'hm-cell', 'data-metric': m, 'data-backend': b, 'data-value': r[c] }, fill);
          });
          drawBoundary(f.g);
          f.holder.appendChild(el('div', { 'class': 'legend' }, m === 'fell' ? 'red: fell, blue: stood' :
            'from ' + fmt(lo, 4) + ' (dark) to ' + fmt(hi, 4) + ' (yellow), over every backend'));
          sec.appendChild(f.holder);
        });
      });
      if (backends.length >= 2) {
        var f = frame('cross-engine agreement', 'agreement');
        var points = {};
        rows.forEach(function (r, i) {
          var key = r[cx] + '\u0000' + r[cy];
          (points[key] = points[key] || { i: i, o: {} }).o[r[C.backend]] = outcome(r);
        });
        var COL = { 'all stand': '#2ca02c', 'all fall': '#7f7f7f', 'one falls': '#d62728', 'failed': '#000000' };
        Object.keys(points).forEach(function (key) {
          var p = points[key], o = backends.map(function (b) { return p.o[b] || 'failed'; });
          var a = o.indexOf('failed') >= 0 ? 'failed' : o.every(function (x) { return x === 'stand'; }) ? 'all stand'
            : o.every(function (x) { return x === 'fall'; }) ? 'all fall' : 'one falls';
          var rect = cellRect(f.g, rows[p.i], p.i, { 'class': 'hm-cell agreement', 'data-agreement': a,
            'data-outcomes': backends.map(function (b, k) { return b + ': ' + o[k]; }).join(', ') }, COL[a]);
          if (rect) rect.querySelector('title').textContent = gx.key + ' = ' + rows[p.i][cx] + ', ' + gy.key + ' = ' + rows[p.i][cy] +
            ': ' + a + ' (' + rect.getAttribute('data-outcomes') + ')';
        });
        f.holder.appendChild(el('div', { 'class': 'legend' }, 'green: all stand, grey: all fall, red: one falls, black: a failed run'));
        sec.appendChild(f.holder);
      }
      if (bnd) boundaryTable(sec, bnd);
    }
    function boundaryTable(parent, bnd) {
      parent.appendChild(el('h2', null, 'Analytic vs simulated boundary'));
      parent.appendChild(el('p', { 'class': 'hint' }, 'Simulated: from the stable end of the axis, the last value before the first fall. ' +
        '"Falls where stable": runs that fell where (5)-(7) hold; "stands where unstable": runs still standing at their end ' +
        'where the linear model diverges (too slowly for the run\'s duration).'));
      if (bnd.error) parent.appendChild(el('p', { 'class': 'note' }, 'No boundary: ' + bnd.error));
      var t = el('table', { 'class': 'boundary-table' });
      var h = el('tr');
      [bnd.other_key, 'I (kg m²)', 'A L (N m)', 'ℓ (m)', 'analytic ' + bnd.gain, 'backend', 'simulated', 'falls where stable', 'stands where unstable']
        .forEach(function (x) { h.appendChild(el('th', null, x)); });
      t.appendChild(h);
      bnd.rows.forEach(function (br) {
        var p = br.plant || {}, sims = Object.keys(br.simulated || {});
        (sims.length ? sims : ['']).forEach(function (b) {
          var sm = b ? br.simulated[b] : {};
          var tr = el('tr', { 'data-other': String(br.other) });
          [String(br.other), fmt(p.inertia_kgm2, 4), fmt(p.al_nm, 4), fmt(p.half_length_m, 4),
            typeof br.analytic === 'number' ? fmt(br.analytic, 5) + ' (stable ' + br.stable + ')' : 'none: ' + (br.why || ''),
            b || '—', b ? fmt(sm.simulated, 4) : '—', b ? String(sm.falls_where_stable) : '—', b ? String(sm.stands_where_unstable) : '—']
            .forEach(function (x) { tr.appendChild(el('td', null, x)); });
          t.appendChild(tr);
        });
      });
      parent.appendChild(t);
    }

    // ---------------------------------------------------------------- 1-D grid, Monte Carlo (uPlot)
    function xyChart(parent, title, xlabel, ylabel, tables, points) {
      var series = [{ label: xlabel }];
      tables.forEach(function (t) {
        series.push({ label: t.label, stroke: t.color, width: points ? 0 : 1.5, paths: points ? function () { return null; } : undefined,
          points: { show: true, size: points ? 6 : 5, fill: t.color }, value: function (u, v) { return fmt(v, 4); } });
      });
      var holder = el('div', { 'class': 'chart sweep-chart', 'data-chart': title });
      parent.appendChild(holder);
      var joined = uPlot.join(tables.map(function (t) { return [t.x, t.y]; }));
      return new uPlot({ title: title, width: 620, height: 220, scales: { x: { time: false }, y: window.zmpctlAxes.yScale() },
        axes: [{ label: xlabel }, window.zmpctlAxes.yAxis(ylabel)], series: series,
        hooks: { draw: [window.zmpctlAxes.expose] } }, joined, holder);
    }
    // x ascending, one y per x (several runs at one x: their mean; uPlot needs increasing x).
    function table(b, xc, yc) {
      var acc = {};
      rows.forEach(function (r) {
        if (r[C.backend] !== b) return;
        var x = num(r[xc]), y = num(r[yc]);
        if (!isFinite(x)) return;
        var a = acc[x] = acc[x] || { n: 0, s: 0 };
        if (isFinite(y)) { a.n++; a.s += y; }
      });
      var xs = Object.keys(acc).map(Number).sort(function (a, b) { return a - b; });
      return { x: xs, y: xs.map(function (x) { return acc[x].n ? acc[x].s / acc[x].n : null; }) };
    }
    function grid1(parent) {
      var g = s.grid[0], xc = ci(g.key);
      var sec = el('section', { 'class': 'sweep-1d' });
      sec.appendChild(el('h2', null, 'Metrics against ' + g.key));
      parent.appendChild(sec);
      if (!g.values.every(function (v) { return typeof v === 'number'; })) {
        sec.appendChild(el('p', { 'class': 'hint' }, 'The swept values are not numbers: see the table of runs.'));
        return;
      }
      metrics.forEach(function (m) {
        xyChart(sec, m, g.key, m, backends.map(function (b, k) {
          var t = table(b, xc, ci(m));
          t.label = b; t.color = COLORS[k % COLORS.length];
          return t;
        }), false);
      });
    }
    function monteCarlo(parent) {
      var sec = el('section', { 'class': 'monte-carlo' });
      sec.appendChild(el('h2', null, 'Monte Carlo: ' + s.samples + ' samples per grid point (seed ' + s.seed + ')'));
      var t = el('table', { 'class': 'outcomes' });
      var h = el('tr');
      ['backend', 'stand', 'fall', 'failed', 'stands'].forEach(function (x) { h.appendChild(el('th', null, x)); });
      t.appendChild(h);
      backends.forEach(function (b) {
        var n = { stand: 0, fall: 0, failed: 0 };
        rows.forEach(function (r) { if (r[C.backend] === b) n[outcome(r)]++; });
        var all = n.stand + n.fall + n.failed;
        var tr = el('tr', { 'data-backend': b });
        [b, String(n.stand), String(n.fall), String(n.failed), all ? (100 * n.stand / all).toFixed(1) + ' %' : '—']
          .forEach(function (x) { tr.appendChild(el('td', null, x)); });
        t.appendChild(tr);
      });
      sec.appendChild(t);
      parent.appendChild(sec);
      var keys = s.value_columns.slice(ngrid);
      var choices = metrics.concat(['steps_completed', 'final_phi_rad', 'final_cop_m']).filter(function (m, k, all) {
        return all.indexOf(m) === k && ci(m) >= 0;
      });
      if (!keys.length || !choices.length) return;
      var pick = el('select', { 'class': 'metric' });
      choices.forEach(function (m) { pick.appendChild(el('option', { value: m }, m)); });
      var lab = el('label', null, 'metric ');
      lab.appendChild(pick);
      sec.appendChild(lab);
      var plots = el('div', { 'class': 'scatter-plots' });
      sec.appendChild(plots);
      var made = [];
      function show(m) {
        made.forEach(function (u) { u.destroy(); });
        made = [];
        plots.textContent = '';
        keys.forEach(function (k) {
          made.push(xyChart(plots, m + ' over ' + k, k, m, backends.map(function (b, j) {
            var tb = scatter(b, ci(k), ci(m));
            tb.label = b; tb.color = COLORS[j % COLORS.length];
            return tb;
          }), true));
        });
      }
      function scatter(b, xc, yc) {
        var pts = [];
        rows.forEach(function (r) {
          if (r[C.backend] === b && isFinite(num(r[xc]))) pts.push([num(r[xc]), num(r[yc])]);
        });
        pts.sort(function (a, c) { return a[0] - c[0]; });
        // Equal x (a key not perturbed in every sample): nudged apart by one ulp-scale step, for uPlot.
        for (var k = 1; k < pts.length; k++) if (pts[k][0] <= pts[k - 1][0]) pts[k][0] = pts[k - 1][0] + Math.abs(pts[k - 1][0]) * 1e-12 + 1e-300;
        return { x: pts.map(function (p) { return p[0]; }), y: pts.map(function (p) { return isFinite(p[1]) ? p[1] : null; }) };
      }
      pick.addEventListener('change', function () { show(pick.value); });
      show(choices[0]);
    }

    // ---------------------------------------------------------------- the runs
    function runsTable(parent) {
      var sec = el('section', { 'class': 'sweep-runs' });
      var limit = 3000;
      sec.appendChild(el('h2', null, 'Runs'));
      if (rows.length > limit) sec.appendChild(el('p', { 'class': 'note' }, 'The first ' + limit + ' of ' + rows.length + ' runs (results.csv has them all).'));
      var t = el('table', { 'class': 'runs-table' });
      var show = ['index', 'backend'].concat(s.value_columns, ['status', 'exit_code'], metrics, ['error']);
      var h = el('tr');
      show.concat(['run']).forEach(function (x) { h.appendChild(el('th', null, x)); });
      t.appendChild(h);
      rows.slice(0, limit).forEach(function (r, i) {
        var tr = el('tr', { 'class': 'run-row ' + outcome(r), 'data-run': r[C.index] });
        show.forEach(function (x) {
          // Metrics to 4 significant digits; the swept and sampled values (the runs' inputs) to 6, so
          // that neighbouring grid values stay apart. The cell as written is the title (and in the details).
          var raw = ci(x) >= 0 ? r[ci(x)] : '', shown = cellText(raw, s.value_columns.indexOf(x) >= 0 ? 6 : 4);
          var td = el('td', { 'data-col': x }, shown);
          if (x === 'error') { td.setAttribute('class', 'error'); td.setAttribute('title', r[C.error]); }
          else if (shown !== raw) { td.setAttribute('class', 'num'); td.setAttribute('title', raw); }
          else if (raw !== '' && isFinite(Number(raw))) td.setAttribute('class', 'num');
          tr.appendChild(td);
        });
        var td = el('td', { 'class': 'run' });
        if (pages[i]) td.appendChild(el('a', { href: pages[i], 'class': 'run-link', 'data-run-id': r[C.id] }, 'open'));
        else td.textContent = 'not kept';
        tr.appendChild(td);
        tr.addEventListener('mouseenter', function () { showDetails(i); });
        tr.addEventListener('click', function () { showDetails(i); });
        t.appendChild(tr);
      });
      sec.appendChild(t);
      parent.appendChild(sec);
    }
  };
})();
