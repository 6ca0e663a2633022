// zmpctl view: the y axis of every uPlot chart of the pages (viewer.js, sweep.js), so that a value can
// be read off without hovering.
//
// uPlot's own choice puts ticks at least `space` px apart at 1, 2, 2.5 or 5 × 10^k, and pads the
// range to round numbers: on a plot some 80 px tall that leaves one or two labels ("0", "0.05").
// Here instead:
// - the range is the data's, with 5 % of it added on each side (a constant signal: ±10 % of its
//   value, or ±1 for 0), so the data fill the plot;
// - the ticks are the multiples of `step`, the largest of 1, 2, 2.5, 5 × 10^k not above the range
//   / 3.5. Consecutive candidates differ by at most a factor 2, so range / step lies in [3.5, 7):
//   3 to 7 labelled ticks whatever the plot's height, each step at most 1.1 / 3.5 = 0.32 of the
//   data's range;
// - each label is the tick's value to 12 significant digits (no 0.30000000000000004); all of an
//   axis' labels in exponent form when one plain label is longer than 7 characters (0.000025 as
//   2.5e-5, and then 0.0001 as 1e-4 beside it).
// The chart's holder (the uPlot root's parent) states what was drawn, for the tests and for a user's
// devtools: data-y-label, data-y-min, data-y-max and data-y-ticks (a JSON array of the labels uPlot
// drew, read from the axis after each draw).
(function () {
  'use strict';
  function niceAtMost(x) {
    var p = Math.pow(10, Math.floor(Math.log10(x)));
    var m = [5, 2.5, 2, 1];
    for (var i = 0; i < m.length; i++) if (m[i] * p <= x * (1 + 1e-12)) return m[i] * p;
    return p / 2;  // log10 rounding put p just above x
  }
  function range(u, min, max) {
    if (min === null || max === null || !isFinite(min) || !isFinite(max)) return [0, 1];
    if (max <= min) {
      var pad = Math.abs(min) * 0.1 || 1;
      return [min - pad, max + pad];
    }
    var margin = (max - min) * 0.05;
    return [min - margin, max + margin];
  }
  function splits(u, axisIdx, min, max) {
    if (!(max > min)) return [];
    var step = niceAtMost((max - min) / 3.5), out = [];
    for (var k = Math.ceil(min / step - 1e-9); k * step <= max + step * 1e-9; k++) out.push(Number((k * step).toPrecision(12)));
    return out;
  }
  function labels(vals) {
    var plain = vals.map(function (v) { return v === null || v === undefined ? null : String(v); });
    var long = plain.some(function (s) { return s !== null && s.length > 7; });
    return long ? vals.map(function (v, i) { return plain[i] === null || v === 0 ? plain[i] : v.toExponential(); }) : plain;
  }
  function expose(u) {
    var holder = u.root.parentNode, axis = u.axes[1], scale = u.scales[axis.scale || 'y'];
    if (!holder || !holder.setAttribute) return;
    holder.setAttribute('data-y-label', axis.label || '');
    holder.setAttribute('data-y-min', String(scale.min));
    holder.setAttribute('data-y-max', String(scale.max));
    holder.setAttribute('data-y-ticks', JSON.stringify((axis._values || []).filter(function (x) { return x !== null; })));
  }
  window.zmpctlAxes = {
    // uPlot options: the y scale, the y axis labelled @p title (name and unit, "CoP (m)"), and the hook
    // that states the drawn axis on the chart's holder (add it to the chart's hooks.draw).
    yScale: function () { return { range: range }; },
    yAxis: function (title) {
      return { label: title, size: 64, splits: splits, values: function (u, vals) { return labels(vals); } };
    },
    expose: expose
  };
})();
